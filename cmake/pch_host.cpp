// The source of the targets that only compile a precompiled header for the others
// (omnipitch_precompiled_headers in cmake/OmnipitchTarget.cmake).
