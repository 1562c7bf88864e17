#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/config_key.h"

namespace hbf {

/// One configuration key: "section.name", its default ("" = unset), a
/// one-line description for --help and docs/config.md, its type and
/// accepted values (common/config_key.h).
using SettingKey = ConfigKey;

/// Effective configuration: every declared key with its value, from (in
/// rising priority) the defaults, the INI files, and the command line.
///
/// INI files are read with Boost.Program_options: `[section]` headers and
/// `name = value` lines; every key is also a command-line option
/// `--section.name value`. Unknown keys are errors. Typed getters validate
/// and throw ConfigError naming the key, the value and what is accepted;
/// those without bounds use the key's declaration.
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

  /// Whether `key` is declared and its value is not empty.
  bool Has(const std::string& key) const;
  /// The value's text ("" = unset); `key` must be declared.
  const std::string& Raw(const std::string& key) const;
  /// The declaration of `key`, which must be declared.
  const ConfigKey& Declaration(const std::string& key) const;

  /// The value as text.
  std::string GetString(const std::string& key) const;
  /// The value, which must be one of `choices`.
  std::string GetChoice(const std::string& key,
                        const std::vector<std::string>& choices) const;
  /// The value, which must be one of the declared choices.
  std::string GetChoice(const std::string& key) const;
  /// The value as a finite number in [min, max].
  double GetDouble(const std::string& key, double min, double max) const;
  /// The value as a finite number in the declared range.
  double GetDouble(const std::string& key) const;
  /// The value as an integer in [min, max] (float notation when integral).
  int64_t GetInt(const std::string& key, int64_t min, int64_t max) const;
  /// The value as an integer in the declared range.
  int64_t GetInt(const std::string& key) const;
  /// The value as a non-negative integer.
  uint64_t GetUint(const std::string& key) const;
  /// The value as a boolean (true/false, 1/0, yes/no, on/off).
  bool GetBool(const std::string& key) const;
  /// Comma-separated doubles.
  std::vector<double> GetDoubleList(const std::string& key) const;

  /// The effective configuration as INI text, one section per prefix, keys
  /// with empty values left out. ParseIniText(ToIni()) restores it.
  std::string ToIni() const;

  /// The declared keys, in declaration order.
  const std::vector<SettingKey>& keys() const { return keys_; }
  /// The files named with --config, in order (not those they include).
  const std::vector<std::string>& config_files() const { return config_files_; }

 private:
  void Store(const std::string& key, const std::string& value,
             const std::string& origin);
  void ParseIniFileNested(const std::string& path, int depth);

  std::vector<SettingKey> keys_;
  std::map<std::string, size_t> index_;  // name -> position in keys_
  std::map<std::string, std::string> values_;
  std::vector<std::string> config_files_;
};

}  // namespace hbf
