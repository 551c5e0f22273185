#include <bipedgen/runtime/bvh_map.h>

#include <fmt/format.h>

#include <array>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <bipedgen/model/input_error.h>
#include <bipedgen/runtime/gait_text.h>

namespace bipedgen::runtime {
namespace {

using gait_text::IsBlank;
using gait_text::Quote;
using gait_text::SplitLines;
using gait_text::Trim;

struct RoleField {
  const char* key;
  std::string BvhJointNames::*name;
};

constexpr std::array<RoleField, 7> kRoles = {{
    {"pelvis", &BvhJointNames::pelvis},
    {"left_thigh", &BvhJointNames::left_thigh},
    {"left_shank", &BvhJointNames::left_shank},
    {"left_foot", &BvhJointNames::left_foot},
    {"right_thigh", &BvhJointNames::right_thigh},
    {"right_shank", &BvhJointNames::right_shank},
    {"right_foot", &BvhJointNames::right_foot},
}};

constexpr char kRoleList[] =
    "pelvis, left_thigh, left_shank, left_foot, right_thigh, right_shank, right_foot";

std::string Where(const std::string& source, std::size_t line, std::size_t column) {
  return fmt::format("{}:{}:{}", source, line + 1, column);
}

}  // namespace

BvhJointNames ReadBvhMap(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  std::string text;
  bool read = false;
  if (fs::is_regular_file(status)) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream buffer;
    if (in) buffer << in.rdbuf();
    read = in && !in.bad();
    text = std::move(buffer).str();
  }
  if (!read) {
    throw InputError({.what = "cannot read the BVH role map",
                      .where = path,
                      .expected = "a readable text file of role = joint name lines",
                      .got = !fs::exists(status)           ? "no such file"
                             : fs::is_directory(status)    ? "a directory"
                             : fs::is_regular_file(status) ? "open or read failed"
                                                           : "a special file",
                      .hint = "check the path given to --bvh-map; relative paths start from the "
                              "working directory"});
  }
  return ParseBvhMap(text, path);
}

BvhJointNames ParseBvhMap(std::string_view text, const std::string& source) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text.starts_with(kBom)) text.remove_prefix(kBom.size());
  BvhJointNames names;
  names.source = source;
  std::array<std::size_t, kRoles.size()> given_on{};  // 1-based line of each role; 0: not given
  const std::vector<std::string_view> lines = SplitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = Trim(lines[i]);
    if (IsBlank(line) || line.starts_with('#')) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) {
      throw InputError({.what = "not a role line",
                        .where = Where(source, i, 1),
                        .expected = "role = joint name, or a # comment",
                        .got = Quote(line),
                        .hint = fmt::format("the roles are {}", kRoleList)});
    }
    const std::string_view role = Trim(line.substr(0, eq));
    const std::string_view joint = Trim(line.substr(eq + 1));
    std::size_t r = 0;
    while (r < kRoles.size() && role != kRoles[r].key) ++r;
    if (r == kRoles.size()) {
      throw InputError({.what = "unknown BVH role",
                        .where = Where(source, i, 1),
                        .expected = fmt::format("one of {}", kRoleList),
                        .got = Quote(role),
                        .hint = "role names are lower case, with the side first: left_thigh"});
    }
    if (given_on[r] != 0) {
      throw InputError({.what = "BVH role given twice",
                        .where = Where(source, i, 1),
                        .expected = "each role once",
                        .got = fmt::format("{} again, first on line {}", role, given_on[r]),
                        .hint = "remove one of the two lines"});
    }
    if (joint.empty()) {
      throw InputError({.what = "no joint name for a BVH role",
                        .where = Where(source, i, 2),
                        .expected = fmt::format("the name of the joint playing {}", role),
                        .got = "nothing after =",
                        .hint = "write the joint's name as the BVH file's JOINT line has it"});
    }
    given_on[r] = i + 1;
    names.*kRoles[r].name = std::string(joint);
  }
  return names;
}

}  // namespace bipedgen::runtime
