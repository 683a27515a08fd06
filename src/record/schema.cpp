#include "hexapod/record/schema.hpp"

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace hexapod::record {

namespace {

std::string read_idl(const std::string& idl_dir, const std::string& type) {
  const std::string path = idl_dir + "/" + type + ".idl";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("schema of " + type + ": cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string ros2idl_schema(const std::string& idl_dir, const std::string& type) {
  static const std::regex include_line(R"re(^\s*#\s*include\s*"([A-Za-z0-9_]+/msg/[A-Za-z0-9_]+)\.idl")re");
  std::string out = read_idl(idl_dir, type);
  std::set<std::string> seen{type};
  std::vector<std::string> pending{type};
  std::vector<std::string> order;
  while (!pending.empty()) {
    const std::string current = pending.front();
    pending.erase(pending.begin());
    std::istringstream lines(current == type ? out : read_idl(idl_dir, current));
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (std::regex_search(line, m, include_line) && seen.insert(m[1].str()).second) {
        pending.push_back(m[1].str());
        order.push_back(m[1].str());
      }
    }
  }
  for (const auto& dep : order) out += "\n" + std::string(80, '=') + "\nIDL: " + dep + "\n" + read_idl(idl_dir, dep);
  return out;
}

}  // namespace hexapod::record
