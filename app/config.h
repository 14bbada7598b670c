#pragma once
// The program's configuration: one table of hierarchical keys (`match.corr_window`)
// with type, default, unit, range and meaning. Values come from the built-in defaults,
// then a YAML file, then `--set key=value`, and are validated before anything is
// elaborated. An unknown key is an error, so a typo never passes silently.
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace uwme::app {

// A configuration error: the message names the key (and file/line when known) and why.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class KeyType { Int, Double, Bool, Choice, String };

struct KeySpec {
  std::string key;
  KeyType type;
  std::string default_value;  // as written in YAML
  std::string unit;           // "" when dimensionless
  double min = 0, max = 0;    // inclusive range for Int/Double (min > max: unbounded)
  std::vector<std::string> choices;  // for Choice
  std::string description;
};

// The single table of keys; docs/config.md is generated from it.
const std::vector<KeySpec>& config_keys();
const KeySpec* find_key(const std::string& key);

using Value = std::variant<std::int64_t, double, bool, std::string>;

class Config {
 public:
  Config();  // all defaults

  // YAML file: nested maps whose leaves are the keys' values.
  void load_yaml_file(const std::string& path);
  void load_yaml_text(const std::string& text, const std::string& origin);
  // `key=value` as given on the command line.
  void set_assignment(const std::string& assignment);
  void set(const std::string& key, const std::string& value, const std::string& origin);

  // Cross-key rules (search window larger than the correlation window, image large
  // enough for the search window, ...). Throws ConfigError naming the key.
  void validate() const;

  std::int64_t get_int(const std::string& key) const;
  double get_double(const std::string& key) const;
  bool get_bool(const std::string& key) const;
  const std::string& get_string(const std::string& key) const;  // Choice and String
  int get_i(const std::string& key) const { return static_cast<int>(get_int(key)); }

  // Where each value came from ("default", "configs/x.yaml:12", "--set").
  const std::string& origin(const std::string& key) const;
  nlohmann::json to_json() const;  // the resolved configuration, nested like the YAML
  std::string to_yaml() const;

 private:
  void validate_partition() const;  // partition.*: what the board can take (validate())
  friend void check_view_limits(const Config& cfg, const std::string& model);
  friend std::vector<std::pair<int, int>> eval_windows(const Config& cfg);
  // The file a key's value came from, for an error message ("" for a default).
  std::string where(const std::string& key) const;
  std::map<std::string, Value> values_;
  std::map<std::string, std::string> origins_;
  const Value& value(const std::string& key, KeyType expected) const;
};

// What a view of the board cannot take although the keys' ranges allow it: the RTL and
// TLM views (the hardware) take match.corr_window ≤ 15, the reference model and eval up
// to 25. Throws ConfigError naming the key and the view's limit; no-op for other models.
void check_view_limits(const Config& cfg, const std::string& model);

// eval.windows as (correlation window, search window) pairs; empty for `config` (the
// match.* keys alone). Throws ConfigError naming the key for a malformed or out-of-range
// setting (Config::validate calls it).
std::vector<std::pair<int, int>> eval_windows(const Config& cfg);

// docs/config.md, generated from the table.
std::string config_markdown();

}  // namespace uwme::app
