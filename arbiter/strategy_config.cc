#include "arbiter/strategy_config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace hbf {
namespace {

struct Preset {
  const char* name;
  CenterKind center;
  ScoreKind score;
  double alpha;
  double percentile;
  SelectKind select;
};

// grl-facts §3.2. M-ED-B keeps GRL's percentile 0.1 (irrelevant for "best").
const Preset kPresets[] = {
    {"DC", CenterKind::kNone, ScoreKind::kNone, 1.0, 1.0,
     SelectKind::kDataCenter},
    {"DB", CenterKind::kNone, ScoreKind::kNone, 1.0, 1.0, SelectKind::kDensity},
    {"M", CenterKind::kNone, ScoreKind::kNone, 1.0, 1.0, SelectKind::kMean},
    {"DCR-B", CenterKind::kNone, ScoreKind::kDataCenterRanking, 0.01, 1.0,
     SelectKind::kBest},
    {"DS-B", CenterKind::kNone, ScoreKind::kDensity, 0.01, 1.0,
     SelectKind::kBest},
    {"M-ED-B", CenterKind::kMean, ScoreKind::kEuclideanDistance, 0.01, 0.1,
     SelectKind::kBest},
    {"DCR-DC", CenterKind::kNone, ScoreKind::kDataCenterRanking, 0.01, 0.25,
     SelectKind::kDataCenter},
    {"DS-DB", CenterKind::kNone, ScoreKind::kDensity, 0.01, 0.25,
     SelectKind::kDensity},
    {"M-ED-M", CenterKind::kMean, ScoreKind::kEuclideanDistance, 0.01, 0.25,
     SelectKind::kMean},
    {"M-ED-DC", CenterKind::kMean, ScoreKind::kEuclideanDistance, 0.01, 0.25,
     SelectKind::kDataCenter},
    {"M-ED-DB", CenterKind::kMean, ScoreKind::kEuclideanDistance, 0.01, 0.25,
     SelectKind::kDensity},
    {"DC-ED-DC", CenterKind::kDataCenter, ScoreKind::kEuclideanDistance, 0.01,
     0.25, SelectKind::kDataCenter},
};

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    out += items[i];
  }
  return out;
}

double ParseNumber(const std::string& key, const std::string& value) {
  const char* begin = value.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (value.empty() || end != begin + value.size() || errno == ERANGE ||
      !std::isfinite(x)) {
    throw std::invalid_argument("strategy key '" + key + "': '" + value +
                                "' is not a finite number");
  }
  return x;
}

std::string FormatNumber(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

}  // namespace

std::string ToString(CenterKind center) {
  switch (center) {
    case CenterKind::kNone:
      return "none";
    case CenterKind::kMean:
      return "mean";
    case CenterKind::kDataCenter:
      return "data_center";
    case CenterKind::kDensity:
      return "density";
  }
  return "?";
}

std::string ToString(ScoreKind score) {
  switch (score) {
    case ScoreKind::kNone:
      return "none";
    case ScoreKind::kEuclideanDistance:
      return "ed";
    case ScoreKind::kDensity:
      return "density";
    case ScoreKind::kDataCenterRanking:
      return "dcr";
  }
  return "?";
}

std::string ToString(SelectKind select) {
  switch (select) {
    case SelectKind::kBest:
      return "best";
    case SelectKind::kMean:
      return "mean";
    case SelectKind::kDataCenter:
      return "data_center";
    case SelectKind::kDensity:
      return "density";
  }
  return "?";
}

void ValidateStrategyConfig(const StrategyConfig& c) {
  const bool has_center = c.center != CenterKind::kNone;
  const bool is_ed = c.score == ScoreKind::kEuclideanDistance;
  if (has_center && !is_ed) {
    throw std::invalid_argument(
        "strategy '" + c.name + "': center=" + ToString(c.center) +
        " needs score=ed (a centre is only used by the ED score); use "
        "center=none with score=" +
        ToString(c.score));
  }
  if (is_ed && !has_center) {
    throw std::invalid_argument(
        "strategy '" + c.name +
        "': score=ed needs a centre: center must be one of mean, "
        "data_center, density");
  }
  if (!(std::isfinite(c.alpha) && c.alpha > 0.0 && c.alpha <= 1.0)) {
    throw std::invalid_argument("strategy '" + c.name + "': alpha=" +
                                FormatNumber(c.alpha) + " must lie in (0, 1]");
  }
  if (!(std::isfinite(c.percentile) && c.percentile > 0.0 &&
        c.percentile <= 1.0)) {
    throw std::invalid_argument("strategy '" + c.name +
                                "': percentile=" + FormatNumber(c.percentile) +
                                " must lie in (0, 1]");
  }
  if (!(std::isfinite(c.radius) && c.radius > 0.0)) {
    throw std::invalid_argument("strategy '" + c.name + "': radius=" +
                                FormatNumber(c.radius) + " must be > 0");
  }
  if (!(std::isfinite(c.dcr_delta) && c.dcr_delta > 0.0)) {
    throw std::invalid_argument("strategy '" + c.name + "': dcr_delta=" +
                                FormatNumber(c.dcr_delta) + " must be > 0");
  }
}

const std::vector<std::string>& StrategyPresetNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Preset& p : kPresets) out.emplace_back(p.name);
    return out;
  }();
  return names;
}

StrategyConfig StrategyPreset(const std::string& name) {
  for (const Preset& p : kPresets) {
    if (name == p.name) {
      StrategyConfig c;
      c.name = p.name;
      c.center = p.center;
      c.score = p.score;
      c.alpha = p.alpha;
      c.percentile = p.percentile;
      c.select = p.select;
      return c;
    }
  }
  throw std::invalid_argument(
      "unknown strategy '" + name +
      "' (names are case-sensitive); accepted: " + Join(StrategyPresetNames()));
}

const std::vector<std::string>& StrategyKeys() {
  static const std::vector<std::string> keys = {
      "center", "score",  "alpha",    "percentile",
      "select", "radius", "dcr_delta"};
  return keys;
}

void SetStrategyKey(const std::string& key, const std::string& value,
                    StrategyConfig* config) {
  StrategyConfig c = *config;
  if (key == "center") {
    if (value == "none")
      c.center = CenterKind::kNone;
    else if (value == "mean")
      c.center = CenterKind::kMean;
    else if (value == "data_center")
      c.center = CenterKind::kDataCenter;
    else if (value == "density")
      c.center = CenterKind::kDensity;
    else
      throw std::invalid_argument("strategy key 'center': '" + value +
                                  "' is not one of none, mean, data_center, "
                                  "density");
  } else if (key == "score") {
    if (value == "none")
      c.score = ScoreKind::kNone;
    else if (value == "ed")
      c.score = ScoreKind::kEuclideanDistance;
    else if (value == "density")
      c.score = ScoreKind::kDensity;
    else if (value == "dcr")
      c.score = ScoreKind::kDataCenterRanking;
    else
      throw std::invalid_argument("strategy key 'score': '" + value +
                                  "' is not one of none, ed, density, dcr");
  } else if (key == "select") {
    if (value == "best")
      c.select = SelectKind::kBest;
    else if (value == "mean")
      c.select = SelectKind::kMean;
    else if (value == "data_center")
      c.select = SelectKind::kDataCenter;
    else if (value == "density")
      c.select = SelectKind::kDensity;
    else
      throw std::invalid_argument("strategy key 'select': '" + value +
                                  "' is not one of best, mean, data_center, "
                                  "density");
  } else if (key == "alpha") {
    c.alpha = ParseNumber(key, value);
  } else if (key == "percentile") {
    c.percentile = ParseNumber(key, value);
  } else if (key == "radius") {
    c.radius = ParseNumber(key, value);
  } else if (key == "dcr_delta") {
    c.dcr_delta = ParseNumber(key, value);
  } else {
    throw std::invalid_argument("unknown strategy key '" + key +
                                "'; accepted: " + Join(StrategyKeys()));
  }
  const bool changed =
      c.center != config->center || c.score != config->score ||
      c.alpha != config->alpha || c.percentile != config->percentile ||
      c.select != config->select || c.radius != config->radius ||
      c.dcr_delta != config->dcr_delta;
  if (changed) c.name = "custom";
  *config = c;
}

std::string DescribeStrategy(const StrategyConfig& c) {
  return c.name + " (center=" + ToString(c.center) +
         " score=" + ToString(c.score) + " alpha=" + FormatNumber(c.alpha) +
         " percentile=" + FormatNumber(c.percentile) +
         " select=" + ToString(c.select) + " radius=" + FormatNumber(c.radius) +
         " dcr_delta=" + FormatNumber(c.dcr_delta) + ")";
}

}  // namespace hbf
