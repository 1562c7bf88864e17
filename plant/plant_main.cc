// hbf-plant: a built-in environment as a plant process (docs/plants.md).
//   hbf-plant --env pendulum [--lcm-url URL] [--name NAME] [--serve] ...
#include <cstdio>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>

#include "common/bus_params.h"
#include "common/command_line.h"
#include "common/lcm_url.h"
#include "common/process_main.h"
#include "common/signals.h"
#include "plant/environment_plant.h"
#include "plant/plant_server.h"
#include "sim/env_factory.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-plant", [&]() -> int {
    po::options_description desc(
        "hbf-plant: serves a built-in environment as a plant process for "
        "hbf-sim with run.env = external (docs/plants.md).\nOptions");
    std::string env_name;
    std::string name;
    hbf::PlantServerOptions options;
    std::string model;
    double sim_timeout_s = 10;
    desc.add_options()                 //
        ("help,h", "print this help")  //
        ("env", po::value<std::string>(&env_name),
         "environment: pendulum, cart_pole, cart_double_pole, "
         "half_cheetah")  //
        ("name", po::value<std::string>(&name),
         "plant name announced (default: the environment's; hbf-sim's "
         "plant.name picks a plant by it)")  //
        ("serve", po::bool_switch(),
         "serve run after run (default: exit after the first run ends)")  //
        ("sim-timeout-s", po::value<double>(&sim_timeout_s)->default_value(10),
         "a run whose sim is silent this long is lost (exit 1)")  //
        ("grl-compat", po::bool_switch(),
         "the original code's cart-pole and double-pole quirks")  //
        ("model", po::value<std::string>(&model),
         "half-cheetah MJCF file (default: the shipped model)")  //
        ("no-realtime-priority", po::bool_switch(),
         "do not ask for SCHED_FIFO for the tick loop");
    hbf::AddBusOptions(&desc, &options.bus, "LCM URL of the run", false);
    po::variables_map vm;
    if (!hbf::ParseCommandLine(argc, argv, desc, &vm)) return hbf::kExitOk;
    if (env_name.empty()) throw std::invalid_argument("missing option --env");
    if (!(sim_timeout_s > 0)) {
      throw std::invalid_argument("--sim-timeout-s must be positive");
    }
    hbf::EnvOptions env_options;
    env_options.grl_compat = vm["grl-compat"].as<bool>();
    env_options.half_cheetah_model = model;
    options.serve_one_run = !vm["serve"].as<bool>();
    options.sim_timeout_s = sim_timeout_s;
    options.realtime_priority = !vm["no-realtime-priority"].as<bool>();
    hbf::CheckBusParams(options.bus);
    hbf::EnvironmentPlant plant(hbf::MakeEnvironment(env_name, env_options),
                                name);
    hbf::InstallStopHandlers();
    hbf::PlantServer server(&plant, options);
    return server.Run();
  });
}
