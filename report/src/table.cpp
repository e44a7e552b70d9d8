#include "omnipitch/report/table.hpp"

#include <fmt/format.h>

#include <cmath>

namespace omnipitch {

Cell::Cell(double value, int decimals) {
  if (std::isfinite(value)) value_ = Number{value, decimals};
}

Cell Cell::whole(std::int64_t value) {
  Cell c;
  c.value_ = value;
  return c;
}

Cell Cell::flag(bool value) {
  Cell c;
  c.value_ = Flag{value};
  return c;
}

Cell Cell::text(std::string value) {
  Cell c;
  c.value_ = std::move(value);
  return c;
}

std::string Cell::csv() const {
  if (const auto* n = std::get_if<Number>(&value_))
    return fmt::format("{:.{}f}", n->value, n->decimals);
  if (const auto* i = std::get_if<std::int64_t>(&value_)) return fmt::format("{}", *i);
  if (const auto* f = std::get_if<Flag>(&value_)) return f->value ? "1" : "0";
  if (const auto* s = std::get_if<std::string>(&value_)) return csvField(*s);
  return "";
}

nlohmann::json Cell::json() const {
  if (const auto* n = std::get_if<Number>(&value_)) return n->value;
  if (const auto* i = std::get_if<std::int64_t>(&value_)) return *i;
  if (const auto* f = std::get_if<Flag>(&value_)) return f->value;
  if (const auto* s = std::get_if<std::string>(&value_)) return *s;
  return nullptr;
}

}  // namespace omnipitch
