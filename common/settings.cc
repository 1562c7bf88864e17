#include "common/settings.h"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <boost/program_options.hpp>

namespace hbf {

namespace po = boost::program_options;

namespace {

// Far more than any configuration (the 64-member maximum is about 20 KB).
constexpr int64_t kMaxConfigFileBytes = 1 << 20;

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

// Options description with every key as an optional string.
po::options_description Describe(const std::vector<SettingKey>& keys) {
  po::options_description description("configuration keys");
  for (const SettingKey& key : keys) {
    description.add_options()(key.name.c_str(), po::value<std::string>(),
                              key.help.c_str());
  }
  return description;
}

// Applies the values Boost parsed, naming the origin in errors.
template <class Parsed>
std::vector<std::pair<std::string, std::string>> Collect(const Parsed& parsed) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& option : parsed.options) {
    if (option.value.empty()) {
      out.emplace_back(option.string_key, "");
    } else {
      out.emplace_back(option.string_key, option.value.back());
    }
  }
  return out;
}

}  // namespace

Settings::Settings(std::vector<SettingKey> keys) : keys_(std::move(keys)) {
  for (const SettingKey& key : keys_) {
    if (values_.count(key.name) != 0) {
      std::abort();  // a key declared twice is a programming error
    }
    const size_t position = index_.size();
    index_[key.name] = position;
    values_[key.name] = key.default_value;
  }
}

void Settings::Store(const std::string& key, const std::string& value,
                     const std::string& origin) {
  auto it = values_.find(key);
  if (it == values_.end()) {
    throw ConfigError(origin + ": unknown key '" + key + "'");
  }
  const std::string trimmed = Trim(value);
  for (char c : trimmed) {
    // The effective configuration is INI text: a '#' starts a comment there
    // and a line break ends the value, so such a value would read back as
    // another run (config.ini, the announcement).
    if (c == '#' || c == '\n' || c == '\r') {
      throw ConfigError(origin + ": " + key + " = '" + trimmed +
                        "': a value may not contain '#' or a line break "
                        "(config.ini would read back differently)");
    }
  }
  it->second = trimmed;
}

void Settings::Set(const std::string& key, const std::string& value) {
  Store(key, value, "setting");
}

bool Settings::ParseCommandLine(int argc, const char* const* argv,
                                std::string* help) {
  po::options_description generic("options");
  generic.add_options()("help,h", "print this help and exit")(
      "config,c", po::value<std::vector<std::string>>()->composing(),
      "INI file to read (several allowed; later ones override earlier "
      "ones; the command line overrides all)");
  po::options_description all;
  all.add(generic).add(Describe(keys_));
  po::parsed_options parsed(&all);
  try {
    parsed = po::command_line_parser(argc, argv).options(all).run();
  } catch (const po::error& e) {
    throw ConfigError(std::string("command line: ") + e.what());
  }
  std::vector<std::pair<std::string, std::string>> cli;
  for (const auto& [key, value] : Collect(parsed)) {
    if (key == "help") {
      std::ostringstream text;
      text << all;
      if (help != nullptr) *help = text.str();
      return false;
    }
    if (key == "config") {
      ParseIniFile(value);
      config_files_.push_back(value);
    } else {
      cli.emplace_back(key, value);
    }
  }
  for (const auto& [key, value] : cli) Store(key, value, "command line");
  return true;
}

void Settings::ParseIniText(const std::string& text,
                            const std::string& origin) {
  std::istringstream stream(text);
  const po::options_description description = Describe(keys_);
  po::parsed_options parsed(&description);
  try {
    parsed = po::parse_config_file(stream, description, false);
  } catch (const po::error& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  for (const auto& [key, value] : Collect(parsed)) Store(key, value, origin);
}

void Settings::ParseIniFile(const std::string& path) {
  ParseIniFileNested(path, 0);
}

void Settings::ParseIniFileNested(const std::string& path, int depth) {
  if (depth > 8) {
    throw ConfigError(path + ": includes nested too deeply (a cycle?)");
  }
  // Only a regular file of a sensible size is a config file: not a folder
  // (an ifstream opens one and reads nothing), not /dev/zero or a pipe.
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw ConfigError("cannot read config file '" + path + "'");
  }
  if (S_ISDIR(info.st_mode)) {
    throw ConfigError("config file '" + path + "' is a folder");
  }
  if (!S_ISREG(info.st_mode)) {
    throw ConfigError("config file '" + path + "' is not a regular file");
  }
  if (info.st_size > kMaxConfigFileBytes) {
    throw ConfigError("config file '" + path + "' is " +
                      std::to_string(info.st_size) +
                      " bytes, more than a configuration can be (" +
                      std::to_string(kMaxConfigFileBytes) + ")");
  }
  std::ifstream file(path);
  if (!file) throw ConfigError("cannot read config file '" + path + "'");
  // "include = other.ini" lines before the first section name files read
  // first (relative to this file's folder), so this file overrides them.
  const size_t slash = path.rfind('/');
  const std::string dir =
      slash == std::string::npos ? "" : path.substr(0, slash + 1);
  std::ostringstream rest;
  std::string line;
  bool in_section = false;
  int number = 0;
  while (std::getline(file, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (!trimmed.empty() && trimmed[0] == '[') in_section = true;
    const size_t eq = trimmed.find('=');
    if (!in_section && eq != std::string::npos &&
        Trim(trimmed.substr(0, eq)) == "include") {
      const std::string target = Trim(trimmed.substr(eq + 1));
      if (target.empty()) {
        throw ConfigError(path + ":" + std::to_string(number) +
                          ": include needs a file name");
      }
      ParseIniFileNested(target[0] == '/' ? target : dir + target, depth + 1);
      rest << "\n";  // keep line numbers
      continue;
    }
    rest << line << "\n";
  }
  ParseIniText(rest.str(), path);
}

bool Settings::Has(const std::string& key) const {
  auto it = values_.find(key);
  return it != values_.end() && !it->second.empty();
}

const std::string& Settings::Raw(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) std::abort();  // undeclared key: programming error
  return it->second;
}

std::string Settings::GetString(const std::string& key) const {
  return Raw(key);
}

const ConfigKey& Settings::Declaration(const std::string& key) const {
  auto it = index_.find(key);
  if (it == index_.end()) std::abort();  // undeclared key: programming error
  return keys_[it->second];
}

std::string Settings::GetChoice(const std::string& key,
                                const std::vector<std::string>& choices) const {
  ConfigKey declaration = ChoiceKey(key, "", choices, "");
  declaration.Check(Raw(key));
  return Raw(key);
}

std::string Settings::GetChoice(const std::string& key) const {
  Declaration(key).Check(Raw(key));
  return Raw(key);
}

double Settings::GetDouble(const std::string& key, double min,
                           double max) const {
  return ParseDouble(Raw(key), DoubleRange::Closed(min, max)).OrThrow(key);
}

double Settings::GetDouble(const std::string& key) const {
  return ParseDouble(Raw(key), Declaration(key).reals).OrThrow(key);
}

int64_t Settings::GetInt(const std::string& key, int64_t min,
                         int64_t max) const {
  return ParseInt64(Raw(key), IntRange{min, max}).OrThrow(key);
}

int64_t Settings::GetInt(const std::string& key) const {
  return ParseInt64(Raw(key), Declaration(key).ints).OrThrow(key);
}

uint64_t Settings::GetUint(const std::string& key) const {
  return ParseUint64(Raw(key)).OrThrow(key);
}

bool Settings::GetBool(const std::string& key) const {
  return ParseBool(key, Raw(key));
}

std::vector<double> Settings::GetDoubleList(const std::string& key) const {
  return ParseDoubleList(key, Raw(key));
}

std::string Settings::ToIni() const {
  // Group by section (the part before the last '.'), in declaration order.
  std::vector<std::string> sections;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>>
      by_section;
  for (const SettingKey& key : keys_) {
    const std::string& value = values_.at(key.name);
    if (value.empty()) continue;
    const size_t dot = key.name.rfind('.');
    const std::string section =
        dot == std::string::npos ? "" : key.name.substr(0, dot);
    const std::string name =
        dot == std::string::npos ? key.name : key.name.substr(dot + 1);
    if (by_section.count(section) == 0) sections.push_back(section);
    by_section[section].emplace_back(name, value);
  }
  std::ostringstream out;
  for (const std::string& section : sections) {
    if (!section.empty()) out << "[" << section << "]\n";
    for (const auto& [name, value] : by_section[section]) {
      out << name << " = " << value << "\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace hbf
