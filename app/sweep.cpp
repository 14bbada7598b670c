#include "app/sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "app/config.h"
#include "app/input.h"
#include "app/outputs.h"
#include "app/plot_script.h"
#include "app/provenance.h"
#include "app/run.h"

extern char** environ;

namespace uwme::app {

namespace fs = std::filesystem;

namespace {

std::string where(const fs::path& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? fmt::format("{}:{}", file.string(), m.line + 1) : file.string();
}

fs::path relative_to(const fs::path& file, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : file.parent_path() / path;
}

std::vector<std::string> scalars(const fs::path& file, const std::string& key, const YAML::Node& list) {
  if (!list.IsSequence() || list.size() == 0)
    throw ConfigError(fmt::format("{}: sweep key '{}': a non-empty list of values is needed", where(file, list), key));
  std::vector<std::string> out;
  for (const YAML::Node& v : list) {
    if (!v.IsScalar())
      throw ConfigError(fmt::format("{}: sweep key '{}': values must be scalars", where(file, v), key));
    out.push_back(v.Scalar());
  }
  return out;
}

std::string point_name(int i) { return fmt::format("{:04d}", i); }

// Point i's configuration as its `uwme-sim run` (run_arguments) resolves it: defaults,
// --config base, --set (set, then the swept values), --model, --frames. The origins name
// the sweep file for read_sweep's messages.
Config resolve_point(const SweepSpec& s, std::size_t i) {
  Config cfg;
  if (!s.base.empty()) cfg.load_yaml_file(s.base.string());
  for (const auto& [k, v] : s.set) cfg.set(k, v, s.file.string() + ": set");
  for (std::size_t k = 0; k < s.keys.size(); ++k) cfg.set(s.keys[k], s.points[i][k], s.file.string() + ": sweep");
  cfg.set("sim.model", s.model, s.file.string() + ": model");
  if (s.frames > 0) cfg.set("sim.frames", std::to_string(s.frames), s.file.string() + ": frames");
  return cfg;
}

// A key's value as point.yaml holds it (and a message shows it).
std::string value_text(const Config& cfg, const KeySpec& k) {
  switch (k.type) {
    case KeyType::Int: return std::to_string(cfg.get_int(k.key));
    case KeyType::Double: return fmt::format("{}", cfg.get_double(k.key));
    case KeyType::Bool: return cfg.get_bool(k.key) ? "true" : "false";
    case KeyType::Choice:
    case KeyType::String: return cfg.get_string(k.key);
  }
  return "";
}

// point.yaml: what the point runs with, so that a re-run into the folder can tell
// whether its results are still the sweep's. `swept` is for the reader; `config` (every
// key, in the table's order) and `input` are what check_point_folder compares.
std::string point_yaml(const SweepSpec& s, std::size_t i, const Config& cfg, const InputIdentity& in) {
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "swept" << YAML::Value << YAML::BeginMap;
  for (std::size_t k = 0; k < s.keys.size(); ++k) y << YAML::Key << s.keys[k] << YAML::Value << s.points[i][k];
  y << YAML::EndMap << YAML::Key << "config" << YAML::Value << YAML::BeginMap;
  for (const KeySpec& k : config_keys()) y << YAML::Key << k.key << YAML::Value << value_text(cfg, k);
  y << YAML::EndMap << YAML::Key << "input" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "path" << YAML::Value << in.path.string();
  y << YAML::Key << "kind" << YAML::Value << in.kind;
  y << YAML::Key << "count" << YAML::Value << std::to_string(in.files.size());
  y << YAML::Key << "bytes" << YAML::Value << std::to_string(in.bytes);
  y << YAML::Key << "ground_truth" << YAML::Value << (in.ground_truth ? "true" : "false");
  y << YAML::Key << "sha256" << YAML::Value << in.sha256;
  y << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const std::string& f : in.files) y << f;
  y << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  return fmt::format("# What point {} of {} runs with: every configuration key as its `uwme-sim run` resolves\n"
                     "# them and the identity of its input. A re-run of the sweep into this folder compares them\n"
                     "# with what the sweep gives then (docs/sweep.md).\n",
                     i, fs::absolute(s.file).lexically_normal().string()) +
         y.c_str() + "\n";
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A point's report.json when the point is done (complete and not interrupted).
std::optional<nlohmann::json> finished_report(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / "report.json", ec)) return std::nullopt;
  try {
    nlohmann::json r = nlohmann::json::parse(read_text(dir / "report.json"));
    if (r.contains("sim") && !r["sim"].value("interrupted", true)) return r;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}
bool point_done(const fs::path& dir) { return finished_report(dir).has_value(); }

std::vector<std::string> run_arguments(const SweepSpec& s, std::size_t i, const fs::path& dir) {
  std::vector<std::string> a = {"run", "--quiet", "--input", s.input.string(), "--out", dir.string(), "--model",
                                s.model};
  if (s.frames > 0) a.insert(a.end(), {"--frames", std::to_string(s.frames)});
  if (!s.base.empty()) a.insert(a.end(), {"--config", s.base.string()});
  for (const auto& [k, v] : s.set) a.insert(a.end(), {"--set", k + "=" + v});
  for (std::size_t k = 0; k < s.keys.size(); ++k) a.insert(a.end(), {"--set", s.keys[k] + "=" + s.points[i][k]});
  return a;
}

// Starts `uwme-sim run` for point i with stdout and stderr into DIR/log.txt.
pid_t spawn_point(const SweepSpec& s, std::size_t i, const fs::path& dir) {
  try {
    return spawn_self(run_arguments(s, i, dir), dir / "log.txt");
  } catch (const std::system_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", dir.string(), e.what()));
  }
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

std::string number(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

SweepSpec read_sweep(const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw ConfigError(fmt::format("{}: cannot read the sweep file", file.string()));
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}: {}", file.string(), e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) throw ConfigError(fmt::format("{}: a sweep file is a map (input, sweep, ...)", file.string()));
  SweepSpec s;
  s.file = file;
  const std::set<std::string> known = {"input", "frames", "model", "base", "set", "sweep"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k))
      throw ConfigError(fmt::format("{}: unknown sweep-file key '{}' (input, frames, model, base, set, sweep)",
                                    where(file, kv.first), k));
  }
  if (!root["input"] || !root["input"].IsScalar())
    throw ConfigError(fmt::format("{}: 'input' (the sequence every point runs) is missing", file.string()));
  s.input = relative_to(file, root["input"].Scalar());
  if (root["frames"]) {
    try {
      s.frames = root["frames"].as<long long>();
    } catch (const YAML::Exception&) {
      throw ConfigError(fmt::format("{}: 'frames' must be a whole number", where(file, root["frames"])));
    }
  }
  if (root["model"]) s.model = root["model"].Scalar();
  if (s.model != "reference" && s.model != "rtl" && s.model != "tlm")
    throw ConfigError(fmt::format("{}: 'model' is reference, rtl or tlm, not '{}'", where(file, root["model"]), s.model));
  if (root["base"]) s.base = relative_to(file, root["base"].Scalar());
  std::set<std::string> seen;
  if (root["set"]) {
    if (!root["set"].IsMap()) throw ConfigError(fmt::format("{}: 'set' is a map key: value", where(file, root["set"])));
    for (const auto& kv : root["set"]) {
      const std::string k = kv.first.as<std::string>();
      if (!find_key(k)) throw ConfigError(fmt::format("{}: set: unknown config key '{}'", where(file, kv.first), k));
      s.set.emplace_back(k, kv.second.Scalar());
      seen.insert(k);
    }
  }
  const YAML::Node sweep = root["sweep"];
  if (!sweep || !sweep.IsSequence() || sweep.size() == 0)
    throw ConfigError(fmt::format("{}: 'sweep' (a list of keys with their values) is missing", file.string()));

  // Each entry: one or more keys whose values go together.
  std::vector<std::vector<std::vector<std::string>>> entries;  // entry -> row -> values
  for (const YAML::Node& e : sweep) {
    if (!e.IsMap() || e.size() != 1)
      throw ConfigError(fmt::format("{}: a sweep entry is `key: [values]` or `zip: {{key: [values], ...}}`",
                                    where(file, e)));
    const std::string head = e.begin()->first.as<std::string>();
    std::vector<std::pair<std::string, std::vector<std::string>>> cols;
    if (head == "zip") {
      const YAML::Node z = e.begin()->second;
      if (!z.IsMap() || z.size() == 0) throw ConfigError(fmt::format("{}: zip: a map of keys to lists", where(file, z)));
      for (const auto& kv : z) cols.emplace_back(kv.first.as<std::string>(), scalars(file, kv.first.as<std::string>(), kv.second));
    } else {
      cols.emplace_back(head, scalars(file, head, e.begin()->second));
    }
    const std::size_t n = cols.front().second.size();
    std::vector<std::vector<std::string>> rows(n);
    for (const auto& [key, values] : cols) {
      if (!find_key(key)) throw ConfigError(fmt::format("{}: sweep: unknown config key '{}'", where(file, e), key));
      if (!seen.insert(key).second)
        throw ConfigError(fmt::format("{}: sweep key '{}' is given twice (or also under set)", where(file, e), key));
      if (values.size() != n)
        throw ConfigError(fmt::format("{}: zip: '{}' has {} values, '{}' has {}", where(file, e), key, values.size(),
                                      cols.front().first, n));
      s.keys.push_back(key);
      for (std::size_t r = 0; r < n; ++r) rows[r].push_back(values[r]);
    }
    entries.push_back(std::move(rows));
  }
  // The product, first entry slowest.
  std::vector<std::vector<std::string>> points = {{}};
  for (const auto& rows : entries) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (const auto& r : rows) {
        std::vector<std::string> q = p;
        q.insert(q.end(), r.begin(), r.end());
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }
  s.points = std::move(points);

  // Every point's configuration must be valid before anything runs.
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    try {
      const Config point = resolve_point(s, i);
      point.validate();
      check_view_limits(point, s.model);  // e.g. match.corr_window > 15 with model rtl/tlm
    } catch (const ConfigError& e) {
      std::string values;
      for (std::size_t k = 0; k < s.keys.size(); ++k) values += (k ? ", " : "") + s.keys[k] + "=" + s.points[i][k];
      throw ConfigError(fmt::format("{}: point {} ({}): {}", file.string(), i, values, e.what()));
    }
  }
  return s;
}

namespace {

// Why point folder `dir` cannot be taken as one of this sweep's, as "ran with KEY = OLD,
// the sweep file now gives NEW" for the first key that differs (the configuration in the
// table's order, then the input: kind, count, files, bytes, ground truth, content, path);
// "" when it ran (or began to run) with just `cfg` on `in`, or never began.
std::string point_difference(const fs::path& dir, const Config& cfg, const InputIdentity& in) {
  const fs::path marker = dir / "point.yaml";
  std::error_code ec;
  if (!fs::exists(marker, ec)) {
    // Without its record a finished point could have run with anything.
    if (fs::exists(dir / "report.json", ec))
      return "holds a report.json but no point.yaml, so what it ran with is not known";
    return "";
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(marker.string());
  } catch (const YAML::Exception& e) {
    return fmt::format("point.yaml cannot be read (line {}: {}), so what it ran with is not known", e.mark.line + 1,
                       e.msg);
  }
  // Const lookups: a missing key gives an undefined node (which must not be asked for its
  // type) instead of being inserted.
  const YAML::Node& const_root = root;
  const auto is = [](const YAML::Node& n, YAML::NodeType::value t) { return n.IsDefined() && n.Type() == t; };
  if (!is(const_root, YAML::NodeType::Map) || !is(const_root["config"], YAML::NodeType::Map) ||
      !is(const_root["input"], YAML::NodeType::Map))
    return "point.yaml is of the older format (only the swept keys), so what else it ran with is not known";
  const auto text = [&is](const YAML::Node& v) -> std::string {
    return !v.IsDefined() ? "(not recorded)" : is(v, YAML::NodeType::Scalar) ? v.Scalar() : "(not a value)";
  };
  const YAML::Node config = const_root["config"];
  for (const KeySpec& k : config_keys()) {
    const std::string old = text(config[k.key]), now = value_text(cfg, k);
    if (old != now) return fmt::format("ran with {} = {}, the sweep file now gives {}", k.key, old, now);
  }
  for (const auto& kv : config) {
    const std::string k = kv.first.as<std::string>();
    if (!find_key(k)) return fmt::format("ran with {} = {}, a key this uwme-sim does not have", k, text(kv.second));
  }
  const YAML::Node input = const_root["input"];
  struct Field {
    const char* name;
    std::string now;
    const char* source;
  };
  const auto first_field = [&](std::initializer_list<Field> fields) -> std::string {
    for (const Field& f : fields) {
      const std::string old = text(input[f.name]);
      if (old != f.now) return fmt::format("ran with input.{} = {}, {} {}", f.name, old, f.source, f.now);
    }
    return "";
  };
  if (std::string d = first_field({{"kind", in.kind, "the input now is"},
                                   {"count", std::to_string(in.files.size()), "the input now has"}});
      !d.empty())
    return d;
  const YAML::Node files = input["files"];
  const bool listed = is(files, YAML::NodeType::Sequence);
  if (!listed || files.size() != in.files.size())
    return fmt::format("ran with input.files = {}, the input now has {} files",
                       listed ? fmt::format("{} files", files.size()) : std::string("(not recorded)"), in.files.size());
  for (std::size_t j = 0; j < in.files.size(); ++j) {
    const std::string old = text(files[j]);
    if (old != in.files[j])
      return fmt::format("ran with input.files[{}] = {}, the input now has {}", j, old, in.files[j]);
  }
  return first_field({{"bytes", std::to_string(in.bytes), "the input now has"},
                      {"ground_truth", in.ground_truth ? "true" : "false", "the input now has"},
                      {"sha256", in.sha256, "the input now has"},
                      {"path", in.path.string(), "the sweep file now gives"}});
}

// A point folder that ran with other settings than the sweep now gives is refused, never
// counted as done and never overwritten.
void check_point_folder(const fs::path& dir, const Config& cfg, const InputIdentity& in) {
  std::string d;
  try {
    d = point_difference(dir, cfg, in);
  } catch (const YAML::Exception& e) {  // a key that is a list, ...
    d = fmt::format("point.yaml cannot be read ({}), so what it ran with is not known", e.msg);
  }
  if (!d.empty()) throw ConfigError(fmt::format("{}: {}; use another --out or remove the folder", dir.string(), d));
}

// Whole or not at all: --merge may read it while a Slurm task writes it.
void write_point_yaml(const fs::path& dir, const std::string& text) {
  const fs::path tmp = dir / "point.yaml.tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f.flush()) throw std::runtime_error(fmt::format("{}: cannot write", (dir / "point.yaml").string()));
  }
  std::error_code ec;
  fs::rename(tmp, dir / "point.yaml", ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot write ({})", (dir / "point.yaml").string(), ec.message()));
}

// OUT/sweep.csv from the points' report.json files; returns the number of points done.
std::size_t write_sweep_csv(const SweepSpec& s, const fs::path& out, const std::map<std::size_t, std::string>& failed) {
  const fs::path points = out / "points";
  std::vector<nlohmann::json> reports(s.points.size());
  bool quality = false;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    std::optional<nlohmann::json> r = finished_report(points / point_name(static_cast<int>(i)));
    if (!r) continue;
    reports[i] = std::move(*r);
    quality = quality || (reports[i].contains("quality") && reports[i]["quality"].contains("ground_truth"));
  }
  std::vector<std::string> header = {"point"};
  header.insert(header.end(), s.keys.begin(), s.keys.end());
  for (const char* c : {"status", "frames", "dropped", "cycles_per_point", "frame_us", "frame_us_max", "budget_met",
                        "fps_max", "kept_pairs", "le", "dsp", "memory_bits", "fits_device", "timing_closure",
                        "deadline_misses", "sustained_fps", "steady_state"})
    header.emplace_back(c);
  if (quality) header.insert(header.end(), {"precision", "recall", "drift_percent"});
  const auto at = [](const nlohmann::json& j, std::initializer_list<const char*> path) {
    const nlohmann::json* n = &j;
    for (const char* p : path) {
      if (!n->is_object() || !n->contains(p)) return nlohmann::json();
      n = &(*n)[p];
    }
    return *n;
  };
  const fs::path csv = out / "sweep.csv";
  const fs::path tmp = out / "sweep.csv.tmp";
  std::ofstream f(tmp);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write", csv.string()));
  const auto write_row = [&f, &header](std::vector<std::string> cells) {
    cells.resize(header.size());  // a point without results has every column, empty
    for (std::size_t c = 0; c < cells.size(); ++c) f << (c ? "," : "") << csv_cell(cells[c]);
    f << "\n";
  };
  write_row(header);
  std::size_t done = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    std::vector<std::string> row = {std::to_string(i)};
    row.insert(row.end(), s.points[i].begin(), s.points[i].end());
    const nlohmann::json& r = reports[i];
    if (r.is_null()) {
      row.push_back(failed.count(i) ? "failed" : "missing");
      write_row(std::move(row));
      continue;
    }
    ++done;
    const nlohmann::json& st = r["stages"];
    const double us_max = st["frame"].value("us_max", 0.0);
    const long long frames = r["sim"].value("frames", 0LL);
    // Frames the point dropped, and whether its datapath fits the device: without them a
    // point that drops frames reads as one that keeps fewer pairs.
    const nlohmann::json dropped = at(r, {"results", "status", "dropped"});
    const nlohmann::json fits = at(r, {"resources", "model", "device", "fits"});
    const long long dropped_frames = dropped.is_number() ? dropped.get<long long>() : 0;
    row.insert(row.end(), {"ok", std::to_string(frames), std::to_string(dropped_frames),
                           number(st["match"].value("cycles_per_point", 0.0)),
                           number(st["frame"].value("us_mean", 0.0)), number(us_max),
                           st["frame"].value("frames_within_budget", -1LL) == frames ? "1" : "0",
                           us_max > 0 ? number(1e6 / us_max) : "", std::to_string(r["results"].value("kept", 0LL))});
    // The resource model's totals (report.json "resources", docs/resources.md) and
    // whether they fit the device.
    if (r.contains("resources") && r["resources"].contains("total")) {
      const nlohmann::json& res = r["resources"]["total"];
      row.insert(row.end(), {std::to_string(res.value("le", 0LL)), std::to_string(res.value("dsp", 0LL)),
                             std::to_string(res.value("memory_bits", 0LL))});
    } else {
      row.insert(row.end(), {"", "", ""});
    }
    row.push_back(fits.is_boolean() ? (fits.get<bool>() ? "1" : "0") : "");
    // Whether every checked clock is below its maximum (report.json "timing_closure").
    const nlohmann::json closed = at(r, {"timing_closure", "met"});
    row.push_back(closed.is_boolean() ? (closed.get<bool>() ? "1" : "0") : "");
    // The schedule's verdicts (report.json "realtime", docs/timing.md).
    const nlohmann::json misses = at(r, {"realtime", "deadline_misses"});
    const nlohmann::json fps = at(r, {"realtime", "sustained_fps"});
    const nlohmann::json steady = at(r, {"realtime", "steady_state"});
    row.push_back(misses.is_number() ? std::to_string(misses.get<long long>()) : "");
    row.push_back(fps.is_number() ? number(fps.get<double>()) : "");
    row.push_back(steady.is_boolean() ? (steady.get<bool>() ? "1" : "0") : "");
    if (quality && r.contains("quality") && r["quality"].contains("ground_truth")) {
      const nlohmann::json& q = r["quality"]["ground_truth"];
      row.insert(row.end(), {number(q.value("precision", 0.0)), number(q.value("recall", 0.0)),
                             number(q.value("drift_percent_of_path", 0.0))});
    }
    write_row(std::move(row));
  }
  f.close();
  fs::rename(tmp, csv);
  return done;
}

void write_slurm(const SweepSpec& s, const SweepOptions& o) {
  const fs::path script = o.out / "sweep.slurm";
  std::ofstream f(script);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write", script.string()));
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  const std::string self = n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : "uwme-sim";
  f << "#!/bin/bash\n"
    << "# One Slurm array task per point of " << fs::absolute(s.file).string() << " (" << s.points.size()
    << " points).\n"
    << "# Submit: sbatch " << fs::absolute(script).string() << "\n"
    << "# Afterwards: uwme-sim sweep --config ... --out ... --merge builds sweep.csv from the points that finished.\n"
    << "#SBATCH --job-name=uwme-sweep\n"
    << "#SBATCH --array=0-" << s.points.size() - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << fs::absolute(o.out / "points").string() << "/slurm-%a.log\n"
    << "set -euo pipefail\n"
    << "exec '" << self << "' sweep --config '" << fs::absolute(s.file).string() << "' --out '"
    << fs::absolute(o.out).string() << "' --point \"$SLURM_ARRAY_TASK_ID\"\n";
  f.close();
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  std::printf("%s\n", script.string().c_str());
}

}  // namespace

int sweep_command(const SweepOptions& o) {
  const SweepSpec s = read_sweep(o.config);
  if (o.jobs < 1) throw ConfigError(fmt::format("--jobs {}: at least 1", o.jobs));
  if (o.point >= static_cast<int>(s.points.size()))
    throw ConfigError(fmt::format("--point {}: the sweep has {} points (0 … {})", o.point, s.points.size(),
                                  s.points.size() - 1));
  std::error_code ec;
  fs::create_directories(o.out / "points", ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create the output folder: {}", o.out.string(), ec.message()));
  if (o.emit == "slurm") {
    write_slurm(s, o);
    return 0;
  }
  if (!o.emit.empty()) throw ConfigError(fmt::format("--emit {}: only 'slurm' is known", o.emit));

  // What every point runs with, and every point folder checked against it before any
  // point runs or sweep.csv is written. A Slurm task (--point K) checks its own point
  // only: the other tasks' folders are being written meanwhile.
  InputIdentity input;
  try {
    input = identify_input(s.input);
  } catch (const InputError& e) {
    throw ConfigError(fmt::format("{}: input: {}", o.config.string(), e.what()));
  }
  std::vector<Config> configs;
  for (std::size_t i = 0; i < s.points.size(); ++i) configs.push_back(resolve_point(s, i));
  const auto selected = [&o](std::size_t i) { return o.merge || o.point < 0 || static_cast<int>(i) == o.point; };
  for (std::size_t i = 0; i < s.points.size(); ++i)
    if (selected(i)) check_point_folder(o.out / "points" / point_name(static_cast<int>(i)), configs[i], input);

  std::map<std::size_t, std::string> failed;
  if (!o.merge) {
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (!selected(i)) continue;
      const fs::path dir = o.out / "points" / point_name(static_cast<int>(i));
      if (point_done(dir)) continue;  // resume: it ran with just this (checked above)
      fs::create_directories(dir, ec);
      write_point_yaml(dir, point_yaml(s, i, configs[i], input));
      todo.push_back(i);
    }
    std::fprintf(stderr, "uwme-sim sweep: %zu points, %zu to run, %d at a time\n", s.points.size(), todo.size(),
                 std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(todo.size(), 1))));
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0, finished = 0;
    int stop = 0;
    while (next < todo.size() || !running.empty()) {
      if (!stop && (stop = g_stop_signal.load()) != 0) {
        // The points running get the signal too (a terminal's Ctrl-C already sent it to
        // the process group; a kill of this process alone did not): each writes its
        // report.json with "interrupted": true and runs again on resume.
        for (const auto& [child, point] : running) ::kill(child, stop);
      }
      while (!stop && next < todo.size() && static_cast<int>(running.size()) < o.jobs) {
        const std::size_t i = todo[next++];
        running[spawn_point(s, i, o.out / "points" / point_name(static_cast<int>(i)))] = i;
      }
      int status = 0;
      // Polled, not blocking: the signal handler restarts a blocking waitpid (SA_RESTART),
      // so a stop would wait for the next point to end.
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid == 0) {
        ::usleep(20000);
        continue;
      }
      if (pid < 0) {
        if (errno == EINTR) continue;
        break;
      }
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      const std::size_t i = it->second;
      running.erase(it);
      ++finished;
      const fs::path dir = o.out / "points" / point_name(static_cast<int>(i));
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && point_done(dir);
      // A point stopped by the signal (before or after its handler was installed) is not
      // a failure: it runs again on resume.
      const bool stopped = stop && ((WIFEXITED(status) && WEXITSTATUS(status) >= 128) || WIFSIGNALED(status));
      if (!ok && !stopped) {
        failed[i] = last_line(dir / "log.txt");
        std::fprintf(stderr, "uwme-sim sweep: point %zu failed: %s\n", i, failed[i].c_str());
      }
      std::fprintf(stderr, "uwme-sim sweep: %zu/%zu done\n", finished, todo.size());
    }
    if (stop) {
      write_sweep_csv(s, o.out, failed);
      std::fprintf(stderr, "uwme-sim sweep: interrupted; run it again to resume\n");
      return 128 + stop;
    }
    if (o.point >= 0) return failed.empty() ? 0 : 1;  // a Slurm task: --merge collects
  }
  const std::size_t done = write_sweep_csv(s, o.out, failed);
  run_plot_script(UWME_PLOT_SWEEP_SCRIPT, o.out / "sweep.csv", "sweep");  // scripts/plot_sweep.py
  std::printf("%s\n", (o.out / "sweep.csv").string().c_str());
  if (done < s.points.size())
    std::fprintf(stderr, "uwme-sim sweep: %zu of %zu points done\n", done, s.points.size());
  return failed.empty() ? 0 : 1;
}

pid_t spawn_self(const std::vector<std::string>& args, const fs::path& log) {
  std::string exe = "/proc/self/exe";  // this uwme-sim
  std::vector<std::string> a = args;
  std::vector<char*> argv{exe.data()};
  for (auto& arg : a) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log_path = log.string();
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::system_error(rc, std::generic_category(), "cannot start uwme-sim");
  return pid;
}

}  // namespace uwme::app
