// kestrel: run, validate and inspect pipelines.
#include <algorithm>
#include <iostream>
#include <sstream>

#include "commands.hpp"

namespace kestrel::cli {

std::string take_option(Args& args, const std::string& name, const std::string& def) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == name) {
      if (i + 1 >= args.size()) throw std::invalid_argument(name + " needs a value");
      std::string v = args[i + 1];
      args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
      return v;
    }
    if (args[i].rfind(name + "=", 0) == 0) {
      std::string v = args[i].substr(name.size() + 1);
      args.erase(args.begin() + static_cast<long>(i));
      return v;
    }
  }
  return def;
}

bool take_flag(Args& args, const std::string& name) {
  auto it = std::find(args.begin(), args.end(), name);
  if (it == args.end()) return false;
  args.erase(it);
  return true;
}

}  // namespace kestrel::cli

namespace {
void usage(std::ostream& os) {
  os << "usage: kestrel <command> [args]\n\n"
        "  run CONFIG [--seed N] [--out DIR] [--realtime] [--max-time S] [--quiet] [--no-report]\n"
        "                          fly the pipeline's mission (simulated clock unless --realtime)\n"
        "      [--live [PORT]] [--pace X]  serve the flight to Foxglove / Lichtblick on ws://127.0.0.1:PORT (8765),\n"
        "                          take operator goals; a live simulated flight runs at real time unless --pace\n"
        "  validate CONFIG         check a pipeline against every plugin's schema\n"
        "  plugins [--json]        list the plugins found, with their parameter schemas\n"
        "  plugins --check NAME    run the plugin's slot's conformance cases, a pass/FAIL line per contract point\n"
        "          [--slot S] [--path P] [--param KEY=VALUE] [--world F] [--all] [--real-lidar DIR]\n"
        "  compare CONFIG --out DIR   planners x problems x seeds (and missions), or any slot's variants flown on\n"
        "                          missions x seeds: table, csv, json, plots (docs/comparisons.md)\n"
        "          [--no-plots] [--dry-run]   --dry-run: check the config and its missions, fly nothing\n"
        "  campaign CONFIG --out DIR [--seeds N] [--jobs J] [--shard i/n]   many seeds and worlds (docs/campaigns.md)\n"
        "  campaign --merge DIR... --out DIR   merge the shards of a campaign\n"
        "  report DIR              plots and an HTML page of a recorded flight\n"
        "  docs                    print the configuration reference (docs/configuration.md)\n"
        "  odometry --plugin NAME --scans DIR --out POSES [--imu FILE] [--deskewed-out DIR] [key=value ...]\n"
        "                          run an odometry plugin over a scan sequence (docs/offline-tools.md),\n"
        "                          an Ouster capture (--pcap FILE --metadata FILE in place of --scans)\n"
        "                          or a ROS 1 bag / ROS 2 MCAP: --bag FILE --lidar-topic T [--imu-topic T]\n"
        "  register TARGET SOURCE --plugin NAME [--initial x y z qx qy qz qw] [--aligned-out FILE] [key=value ...]\n"
        "                          register two scans with an odometry plugin, print T_target_source\n"
        "  eval-poses REFERENCE ESTIMATE [--plot OUT.png]   ATE, RPE and drift of a trajectory\n"
        "  export-sequence RECORDING --out DIR [--format pcd|ply|bin]   a flight's sweeps as a scan sequence\n"
        "                          or an Ouster capture's (--pcap FILE --metadata FILE) with its IMU,\n"
        "                          or a ROS 1 bag's / MCAP file's: --bag FILE --lidar-topic T [--imu-topic T]\n"
        "  map --plugin NAME --scans DIR (--poses POSES | --odometry NAME) [--out DIR] [key=value ...]\n"
        "                          run a mapping plugin over a scan sequence: PCD, PLY, .bt (docs/offline-tools.md),\n"
        "                          an Ouster capture (--pcap FILE --metadata FILE in place of --scans)\n"
        "                          or a ROS 1 bag / ROS 2 MCAP: --bag FILE --lidar-topic T [--imu-topic T]\n";
}

// The usage lines of one command (its line and the indented lines under it),
// or false when the command has none.
bool command_usage(const std::string& verb, std::ostream& os) {
  std::ostringstream all;
  usage(all);
  std::istringstream in(all.str());
  bool found = false, inside = false;
  for (std::string line; std::getline(in, line);) {
    const bool command_line = line.rfind("  ", 0) == 0 && line.size() > 2 && line[2] != ' ';
    if (command_line) inside = line.rfind("  " + verb + " ", 0) == 0 || line == "  " + verb;
    if (inside) os << (command_line ? "usage: kestrel " + line.substr(2) : line) << "\n";
    found = found || inside;
  }
  return found;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace kestrel::cli;
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string verb = argv[1];
  Args args(argv + 2, argv + argc);
  // `kestrel COMMAND --help`: that command's usage, not "--help" taken as a file.
  if (std::find(args.begin(), args.end(), "--help") != args.end() || std::find(args.begin(), args.end(), "-h") != args.end()) {
    std::ostringstream lines;
    if (command_usage(verb, lines)) {
      std::cout << lines.str();
      return 0;
    }
  }
  try {
    if (verb == "run") return cmd_run(args);
    if (verb == "validate") return cmd_validate(args);
    if (verb == "plugins") return cmd_plugins(args);
    if (verb == "docs") return cmd_docs(args);
    if (verb == "report") return cmd_report(args);
    if (verb == "compare") return cmd_compare(args);
    if (verb == "campaign") return cmd_campaign(args);
    if (verb == "odometry") return cmd_odometry(args);
    if (verb == "eval-poses") return cmd_eval_poses(args);
    if (verb == "export-sequence") return cmd_export_sequence(args);
    if (verb == "map") return cmd_map(args);
    if (verb == "register") return cmd_register(args);
    if (verb == "-h" || verb == "--help" || verb == "help") {
      usage(std::cout);
      return 0;
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "kestrel " << verb << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kestrel " << verb << ": error: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "kestrel: unknown command '" << verb << "'\n";
  usage(std::cerr);
  return 2;
}
