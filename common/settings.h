#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbf {

/// Bad configuration or arguments: the message names the key and what is
/// accepted. Process mains print it and exit with code 2.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One configuration key: "section.name", its default ("" = unset) and a
/// one-line description for --help and docs/config.md.
struct SettingKey {
  std::string name;
  std::string default_value;
  std::string help;
};

/// Effective configuration: every declared key with its value, from (in
/// rising priority) the defaults, the INI files, and the command line.
///
/// INI files are read with Boost.Program_options: `[section]` headers and
/// `name = value` lines; every key is also a command-line option
/// `--section.name value`. Unknown keys are errors. Typed getters validate
/// and throw ConfigError naming the key.
class Settings {
 public:
  explicit Settings(std::vector<SettingKey> keys);

  /// Parses `argc`/`argv` (which may name INI files with --config, several
  /// times; later files override earlier ones) on top of the defaults.
  /// Returns false when --help was asked (the help text is in `help`).
  bool ParseCommandLine(int argc, const char* const* argv, std::string* help);

  /// Parses INI text (e.g. a published effective config) on top of the
  /// current values. `origin` names the source in error messages.
  void ParseIniText(const std::string& text, const std::string& origin);

  /// Parses an INI file on top of the current values. Lines
  /// `include = FILE` before the first section read FILE first (relative to
  /// the including file), so the including file overrides what it includes.
  void ParseIniFile(const std::string& path);

  /// Sets one key (it must be declared).
  void Set(const std::string& key, const std::string& value);

  bool Has(const std::string& key) const;  // declared and not empty
  const std::string& Raw(const std::string& key) const;

  std::string GetString(const std::string& key) const;
  std::string GetChoice(const std::string& key,
                        const std::vector<std::string>& choices) const;
  double GetDouble(const std::string& key, double min, double max) const;
  int64_t GetInt(const std::string& key, int64_t min, int64_t max) const;
  uint64_t GetUint(const std::string& key) const;
  bool GetBool(const std::string& key) const;
  /// Comma-separated doubles.
  std::vector<double> GetDoubleList(const std::string& key) const;

  /// The effective configuration as INI text, one section per prefix, keys
  /// with empty values left out. ParseIniText(ToIni()) restores it.
  std::string ToIni() const;

  const std::vector<SettingKey>& keys() const { return keys_; }

 private:
  void Store(const std::string& key, const std::string& value,
             const std::string& origin);
  void ParseIniFileNested(const std::string& path, int depth);

  std::vector<SettingKey> keys_;
  std::map<std::string, std::string> values_;
};

}  // namespace hbf
