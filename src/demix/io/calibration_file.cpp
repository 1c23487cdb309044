#include "demix/io/calibration_file.hpp"

#include <fmt/format.h>

#include <sstream>

#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"

namespace demix {

namespace {

std::string commented(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out += line.empty() ? "#\n" : "# " + line + "\n";
  return out;
}

std::string valueText(const CalibrationFile::Value& v) {
  if (const double* d = std::get_if<double>(&v)) return fmt::format("{}", *d);
  if (const long* i = std::get_if<long>(&v)) return fmt::format("{}", *i);
  return "\"" + std::get<std::string>(v) + "\"";  // paths and names: TOML basic strings
}

std::string entries(const std::vector<CalibrationFile::Entry>& list) {
  std::string out;
  for (const auto& e : list)
    out += e.key + " = " + valueText(e.value) + (e.comment.empty() ? "" : "  # " + e.comment) + "\n";
  return out;
}

}  // namespace

std::vector<CalibrationFile::Entry> elasticEntries(const MicroMacroParams& p) {
  return {{"alpha", p.alpha, ""}, {"beta", p.beta, ""}, {"gamma", p.gamma, ""}};
}

void writeCalibrationFile(const std::filesystem::path& file, const CalibrationFile& c) {
  std::string text = commented(c.heading) + "[material]\n" + entries(c.material);
  for (const auto& t : c.tables) text += "\n" + commented(t.comment) + "[" + t.name + "]\n" + entries(t.entries);
  text += "\n# alpha, beta, gamma belong to these: a scenario with others is refused.\n";
  text += fmt::format("[packing]\ninteraction_range = {}\n", c.packing.interactionRange);
  if (c.packing.radiusRatio > 0) text += fmt::format("radius_ratio = {}  # Rmax / Rmin of the padding\n", c.packing.radiusRatio);
  TextFile out(file);
  out.write(text);
  out.close();
}

}  // namespace demix
