#include "omnipitch/calib/localizing_observer.hpp"

#include <memory>
#include <optional>
#include <utility>

#include "omnipitch/calib/center_check.hpp"

namespace omnipitch {

RefineObserver localizingObserver(std::function<cv::Mat(std::size_t)> frame, const FieldSpec& field,
                                  LocalizerSetup setup, LocalizationHeard heard) {
  // The observer is copied by std::function: the localizer of the last calibration is
  // shared state, made once per calibration rather than once per frame.
  struct State {
    std::function<cv::Mat(std::size_t)> frame;
    std::shared_ptr<const NearestLineGrid> field;  // made once: it depends on the field alone
    LocalizerSetup setup;
    LocalizationHeard heard;
    std::optional<RadialCalibration> calibration;
    std::optional<Localizer> localizer;
  };
  auto state =
      std::make_shared<State>(State{std::move(frame),
                                    std::make_shared<const NearestLineGrid>(FieldModel(field)),
                                    std::move(setup),
                                    std::move(heard),
                                    {},
                                    {}});
  return [state](std::size_t i, const RadialCalibration& c) -> std::optional<RefineFrame> {
    const cv::Mat image = state->frame(i);
    if (!state->calibration || !(*state->calibration == c)) {
      state->localizer.emplace(makeLocalizer(c, state->field, state->setup));
      state->calibration = c;
    }
    const Localization r = state->localizer->localize(image);
    const std::optional<RefineFrame> observed = centerCheckFrame(r);
    if (state->heard) state->heard(i, r, observed);
    return observed;
  };
}

}  // namespace omnipitch
