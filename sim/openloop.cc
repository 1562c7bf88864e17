#include "sim/openloop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <boost/program_options.hpp>

#include "common/clock.h"
#include "common/lcm_bus.h"
#include "common/number_parse.h"
#include "common/process_main.h"
#include "common/run_key_policy.h"
#include "common/signals.h"
#include "plant/external_plant.h"
#include "run/plant_session.h"
#include "sim/action_limits.h"

namespace hbf {
namespace {

namespace po = boost::program_options;

po::options_description Options() {
  po::options_description desc(
      "hbf-openloop: drive an environment open-loop from an action CSV and "
      "print its trajectory as CSV.\nOptions");
  desc.add_options()                 //
      ("help,h", "print this help")  //
      ("env", po::value<std::string>(),
       "environment: pendulum, cart_pole, cart_double_pole, half_cheetah; "
       "or external: a plant process, over the plant protocol in "
       "lockstep")  //
      ("seed", po::value<uint64_t>(), "seed of the start-state distribution")(
          "actions", po::value<std::string>(),
          "CSV file, one row of action_dim numbers per step ('#' comments)")  //
      ("test", po::bool_switch(), "use the test-episode start distribution")(
          "grl-compat", po::bool_switch(),
          "reproduce the original code's quirks (cart pole, double pole)")  //
      ("output", po::value<std::string>(),
       "trajectory CSV to write (default: standard output)")  //
      ("model", po::value<std::string>(),
       "half-cheetah MJCF file (default: the installed model)")  //
      ("plant", po::value<std::string>(),
       "--env external: the plant's name (default: the first plant that "
       "joins)")  //
      ("lcm-url", po::value<std::string>(),
       "--env external: the plant's LCM URL (default "
       "udpm://239.255.76.67:7667?ttl=0)")  //
      ("key-file", po::value<std::string>(),
       "--env external: run key file (hbf-keygen), as the plant's")  //
      ("insecure", po::bool_switch(),
       "--env external: a ttl=1 URL without a key")  //
      ("join-timeout-s", po::value<double>(),
       "--env external: how long to wait for the plant's spec, s (default "
       "10); no plant by then is an error, exit code 1");
  return desc;
}

// Options only --env external takes.
constexpr const char* kPlantOptions[] = {"plant", "lcm-url", "key-file",
                                         "join-timeout-s"};

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::string FormatDouble(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

void WriteVector(std::ostream& out, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) out << ',' << FormatDouble(v[i]);
}

void WriteEmpty(std::ostream& out, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i) out << ',';
}

}  // namespace

std::optional<OpenLoopArgs> ParseOpenLoopArgs(int argc, const char* const* argv,
                                              std::ostream& help_out) {
  const po::options_description desc = Options();
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw std::invalid_argument(e.what());
  }
  if (vm.count("help")) {
    help_out << desc << "\n";
    return std::nullopt;
  }
  for (const char* required : {"env", "seed", "actions"}) {
    if (!vm.count(required)) {
      throw std::invalid_argument(std::string("missing option --") + required);
    }
  }
  OpenLoopArgs args;
  args.env = vm["env"].as<std::string>();
  const bool external = args.env == kExternalEnv;
  for (const char* option : kPlantOptions) {
    if (vm.count(option) && !external) {
      throw std::invalid_argument(std::string("--") + option +
                                  " is for --env external only");
    }
  }
  if (vm["insecure"].as<bool>() && !external) {
    throw std::invalid_argument("--insecure is for --env external only");
  }
  if (external && (vm["grl-compat"].as<bool>() || vm.count("model"))) {
    throw std::invalid_argument(
        "--grl-compat and --model are not for --env external: the plant "
        "process has its own options");
  }
  args.seed = vm["seed"].as<uint64_t>();
  args.actions_path = vm["actions"].as<std::string>();
  args.test = vm["test"].as<bool>();
  args.env_options.grl_compat = vm["grl-compat"].as<bool>();
  if (vm.count("output")) args.output_path = vm["output"].as<std::string>();
  if (vm.count("model")) {
    args.env_options.half_cheetah_model = vm["model"].as<std::string>();
  }
  if (vm.count("plant")) args.plant_name = vm["plant"].as<std::string>();
  if (vm.count("lcm-url")) args.lcm_url = vm["lcm-url"].as<std::string>();
  if (vm.count("key-file")) args.key_file = vm["key-file"].as<std::string>();
  args.insecure = vm["insecure"].as<bool>();
  if (vm.count("join-timeout-s")) {
    args.join_timeout_s = vm["join-timeout-s"].as<double>();
    if (!std::isfinite(args.join_timeout_s) || args.join_timeout_s <= 0) {
      throw std::invalid_argument(
          "--join-timeout-s must be a positive number of seconds");
    }
  }
  if (external) ValidateLcmUrl(args.lcm_url);
  return args;
}

std::vector<Eigen::VectorXd> ParseActionCsv(std::istream& in,
                                            const std::string& source,
                                            int action_dim) {
  std::vector<Eigen::VectorXd> actions;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_number) + ": ";
    std::vector<double> row;
    std::stringstream fields(trimmed);
    std::string field;
    int column = 0;
    // getline drops a trailing empty field; count separators to catch "1,".
    const auto separators =
        static_cast<int>(std::count(trimmed.begin(), trimmed.end(), ','));
    while (std::getline(fields, field, ',')) {
      ++column;
      const std::string text = Trim(field);
      if (text.empty()) {
        throw std::invalid_argument(where + "field " + std::to_string(column) +
                                    " is empty");
      }
      // Overflow gives infinity and is rejected with it; underflow to a
      // tiny or zero value is accepted.
      const Parsed<double> value = ParseDouble(text);
      if (value.problem == NumberProblem::kNotANumber) {
        throw std::invalid_argument(where + "field " + std::to_string(column) +
                                    " '" + text + "' is not a number");
      }
      if (!value.ok()) {
        throw std::invalid_argument(where + "field " + std::to_string(column) +
                                    " '" + text + "' is not finite");
      }
      row.push_back(value.value);
    }
    if (separators + 1 != static_cast<int>(row.size())) {
      throw std::invalid_argument(where + "field " +
                                  std::to_string(separators + 1) + " is empty");
    }
    if (static_cast<int>(row.size()) != action_dim) {
      throw std::invalid_argument(where + "expected " +
                                  std::to_string(action_dim) +
                                  " numbers per row (the action width), got " +
                                  std::to_string(row.size()));
    }
    actions.push_back(Eigen::Map<Eigen::VectorXd>(row.data(), action_dim));
  }
  if (actions.empty()) {
    throw std::invalid_argument(source + ": no action rows");
  }
  return actions;
}

std::vector<Eigen::VectorXd> ReadActionFile(const std::string& path,
                                            int action_dim) {
  std::ifstream in(path);
  if (!in)
    throw std::invalid_argument("cannot open action file '" + path + "'");
  return ParseActionCsv(in, path, action_dim);
}

Eigen::VectorXd ClipToBounds(const EnvSpec& spec,
                             const Eigen::Ref<const Eigen::VectorXd>& action) {
  AppliedAction(spec, action);  // checks the width and the values
  return ClampToBounds(spec, action);
}

OpenLoopSummary RunOpenLoop(Environment& env, uint64_t seed, bool test,
                            const std::vector<Eigen::VectorXd>& actions,
                            std::ostream& csv, bool clip_to_bounds) {
  const EnvSpec& spec = env.Spec();
  csv << "step";
  for (int i = 0; i < spec.state_dim; ++i) csv << ",state_" << i;
  for (int i = 0; i < spec.observation_dim; ++i) csv << ",obs_" << i;
  for (int i = 0; i < spec.encoded_dim; ++i) csv << ",enc_" << i;
  for (int i = 0; i < spec.action_dim; ++i) csv << ",action_" << i;
  csv << ",reward,absorbing,timeout\n";

  env.Seed(seed);
  env.Reset(test);
  csv << 0;
  WriteVector(csv, env.State());
  WriteVector(csv, env.Observation());
  WriteVector(csv, env.EncodedObservation());
  WriteEmpty(csv, spec.action_dim + 1);
  csv << ",0,0\n";

  OpenLoopSummary summary;
  for (const Eigen::VectorXd& action : actions) {
    if (summary.episode_ended) {
      ++summary.unused_actions;
      continue;
    }
    // The environment applies `applied` whether it is given `action` or
    // `applied` (clipping twice is clipping once).
    const Eigen::VectorXd applied = clip_to_bounds
                                        ? ClipToBounds(spec, action)
                                        : AppliedAction(spec, action);
    const StepResult r = env.Step(applied);
    ++summary.steps;
    summary.total_return += r.reward;
    summary.episode_ended = r.absorbing || r.timeout;
    csv << env.EpisodeStep();
    WriteVector(csv, env.State());
    WriteVector(csv, env.Observation());
    WriteVector(csv, env.EncodedObservation());
    WriteVector(csv, applied);
    csv << ',' << FormatDouble(r.reward) << ',' << (r.absorbing ? 1 : 0) << ','
        << (r.timeout ? 1 : 0) << '\n';
  }
  csv.flush();
  return summary;
}

namespace {

// The output stream: `out`, or the file args.output_path (opened here).
std::ostream& OpenOutput(const OpenLoopArgs& args, std::ostream& out,
                         std::ofstream* file) {
  if (args.output_path.empty()) return out;
  file->open(args.output_path);
  if (!*file) {
    throw std::invalid_argument("cannot write output file '" +
                                args.output_path + "'");
  }
  return *file;
}

void ReportSummary(const std::string& name, const OpenLoopSummary& summary,
                   std::ostream& err) {
  err << "hbf-openloop: " << name << ", " << summary.steps << " steps, return "
      << FormatDouble(summary.total_return) << "\n";
  if (summary.unused_actions > 0) {
    err << "hbf-openloop: the episode ended after step " << summary.steps
        << "; the remaining " << summary.unused_actions
        << " action rows were not used\n";
  } else if (!summary.episode_ended) {
    err << "hbf-openloop: the actions ran out before the episode ended\n";
  }
}

// A fresh run id for the plant to bind to: random, positive, below 2^61.
int64_t FreshRunId() {
  std::random_device device;
  const uint64_t high = device();
  const uint64_t low = device();
  return static_cast<int64_t>((high << 28) + low + 1);
}

// --env external: joins the plant, drives it in lockstep, stops it.
int RunExternal(const OpenLoopArgs& args, std::ostream& out,
                std::ostream& err) {
  ResolveRunKey(args.lcm_url, args.key_file, args.insecure);
  std::ofstream file;
  std::ostream& csv = OpenOutput(args, out, &file);
  std::unique_ptr<LcmBus> bus;
  try {
    bus = std::make_unique<LcmBus>(args.lcm_url);
  } catch (const std::runtime_error& e) {
    err << "hbf-openloop: error: LCM cannot start on " << args.lcm_url << ": "
        << e.what() << "\n";
    return kExitFailure;
  }
  ConfigureRunKey(bus.get(), args.key_file, args.insecure, "[hbf-openloop]");
  PlantSession::Options options;
  options.run_id = FreshRunId();
  options.plant_name = args.plant_name;
  options.realtime = false;
  options.resend_us = 1'000'000;
  options.timeout_us = 3'000'000;
  bus->SetRunFilter(options.run_id);
  InstallStopHandlers();
  LcmBus* const b = bus.get();
  ExternalPlant plant(
      b, options,
      [b](int64_t timeout_us) {
        b->HandleTimeoutUs(timeout_us);
        return !StopRequested();
      },
      "[hbf-openloop]");
  const std::string wanted = args.plant_name.empty()
                                 ? std::string("a plant (any name)")
                                 : "plant " + args.plant_name;
  err << "hbf-openloop: waiting for " << wanted << " on " << args.lcm_url
      << " (run " << options.run_id << ")\n";
  try {
    plant.Join(
        MonotonicMicros() + static_cast<int64_t>(args.join_timeout_s * 1e6),
        "--join-timeout-s");
  } catch (const PlantError&) {
    if (StopRequested()) {
      err << "hbf-openloop: stopped while waiting for " << wanted << "\n";
      return kExitStopped;
    }
    err << "hbf-openloop: error: no " << wanted << " joined on " << args.lcm_url
        << " within --join-timeout-s = " << FormatDouble(args.join_timeout_s)
        << " s";
    if (!plant.session().last_spec_error().empty()) {
      err << "; refused: " << plant.session().last_spec_error();
    }
    err << "\n";
    return kExitFailure;
  }
  const EnvSpec& spec = plant.Spec();
  err << "hbf-openloop: plant " << spec.name << " joined: action "
      << spec.action_dim << ", state " << spec.state_dim << ", observation "
      << spec.observation_dim << " (" << spec.encoded_dim
      << " encoded), time limit " << spec.max_episode_steps << " steps\n";
  OpenLoopSummary summary;
  try {
    const std::vector<Eigen::VectorXd> actions =
        ReadActionFile(args.actions_path, spec.action_dim);
    summary = RunOpenLoop(plant, args.seed, args.test, actions, csv,
                          /*clip_to_bounds=*/true);
  } catch (const std::runtime_error& e) {
    // The plant was lost (PlantError), or the bus failed.
    plant.Stop();
    err << "hbf-openloop: error: " << e.what() << "\n"
        << "hbf-openloop: " << plant.Describe() << "\n";
    return StopRequested() ? kExitStopped : kExitFailure;
  } catch (...) {
    plant.Stop();  // a bad action file: the plant need not wait for us
    throw;
  }
  plant.Stop();
  if (!csv) throw std::runtime_error("writing the trajectory failed");
  ReportSummary(spec.name, summary, err);
  err << "hbf-openloop: " << plant.Describe() << "\n";
  return kExitOk;
}

}  // namespace

int OpenLoopMain(int argc, const char* const* argv, std::ostream& out,
                 std::ostream& err) {
  try {
    const std::optional<OpenLoopArgs> args = ParseOpenLoopArgs(argc, argv, out);
    if (!args) return 0;
    if (args->env == kExternalEnv) return RunExternal(*args, out, err);
    const std::unique_ptr<Environment> env =
        MakeEnvironment(args->env, args->env_options);
    const std::vector<Eigen::VectorXd> actions =
        ReadActionFile(args->actions_path, env->Spec().action_dim);
    std::ofstream file;
    std::ostream& csv = OpenOutput(*args, out, &file);
    const OpenLoopSummary summary =
        RunOpenLoop(*env, args->seed, args->test, actions, csv);
    if (!csv) {
      throw std::runtime_error("writing the trajectory failed");
    }
    ReportSummary(args->env, summary, err);
    return 0;
  } catch (const std::invalid_argument& e) {
    err << "hbf-openloop: error: " << e.what() << "\n";
    return 2;
  } catch (const std::runtime_error& e) {
    err << "hbf-openloop: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace hbf
