// midhmi: the command-line front end. Exit codes: 0 success, 1 failure,
// 2 bad input (a malformed file or field) or a wrong command line.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "midhmi/core/error.hpp"
#include "midhmi/core/version.hpp"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int, char**);
};

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"demo", "decode a simulated session of a new subject with the default model: table and report", midhmi::cli::run_demo},
      {"pose", "estimate the hand pose from an IMU CSV (Soft-ZUPT or ZUPT-EKF)", midhmi::cli::run_pose},
      {"calibrate", "estimate q_offset (IMU world to motion-capture world) with Ceres", midhmi::cli::run_calibrate},
      {"simulate", "simulate sessions with ground truth (synthetic data)", midhmi::cli::run_simulate},
      {"import", "import recordings from CSV files or the Myo Armband Dataset", midhmi::cli::run_import},
      {"decode", "decode a recording offline through the live Decoder, with metrics", midhmi::cli::run_decode},
      {"infer", "run one network of a model file on windows from a safetensors file", midhmi::cli::run_infer},
      {"eval-baselines", "classical sEMG baselines on the Myo Armband Dataset or any recordings", midhmi::cli::run_eval_baselines},
      {"eval-transfer", "pre-training on other people and adaptation, on the Myo Armband Dataset", midhmi::cli::run_eval_transfer},
      {"eval-force", "MCF-Net against ridge regression on real grip-force recordings", midhmi::cli::run_eval_force},
      {"eval-ablation", "ADF-Net fusions and MCF-Net inputs, with and without attention, per subject", midhmi::cli::run_eval_ablation},
      {"eval-pose", "evaluate the pose pipelines on trials with reference positions", midhmi::cli::run_eval_pose},
      {"eval-online", "what reaches the robot, over simulated people a model never saw", midhmi::cli::run_eval_online},
      {"probe", "decode a raw byte capture (LP-BUS, MYO, armband stream) to CSV", midhmi::cli::run_probe},
      {"train", "train ADF-Net, the MCF-Nets and the stationarity MLP on recordings", midhmi::cli::run_train},
      {"adapt", "adapt a trained model to a new user without labels (BatchNorm statistics)", midhmi::cli::run_adapt},
      {"replay", "stream a recording over TCP/UDP as the devices would", midhmi::cli::run_replay},
      {"serve", "the online interface: device streams in, teleop commands out", midhmi::cli::run_serve},
      {"console", "the operator's live page of a running serve, from its commands", midhmi::cli::run_console},
      {"record", "a guided recording of a new user: cues on the console or the terminal, labels from them", midhmi::cli::run_record},
      {"keygen", "write a new key file for authenticated device streams and commands", midhmi::cli::run_keygen},
      {"report", "write an HTML report (plots) for a decode of a recording", midhmi::cli::run_report},
  };
  return list;
}

void print_usage(std::ostream& os) {
  os << "usage: midhmi <command> [options]   (midhmi <command> --help for each)\n\ncommands:\n";
  std::size_t width = 0;
  for (const auto& c : commands()) width = std::max(width, std::strlen(c.name));
  for (const auto& c : commands())
    os << "  " << c.name << std::string(width + 2 - std::strlen(c.name), ' ') << c.summary << "\n";
  os << "\n  --version   print the version\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(std::cout);
    return 0;
  }
  if (name == "--version") {
    std::cout << "midhmi " << midhmi::library_version() << "\n";
    return 0;
  }
  for (const auto& c : commands()) {
    if (name != c.name) continue;
    try {
      return c.run(argc - 1, argv + 1);
    } catch (const midhmi::cli::UsageError& e) {
      std::cerr << "midhmi " << name << ": " << e.what() << "\n(see midhmi " << name << " --help)\n";
      return 2;
    } catch (const midhmi::InputError& e) {
      std::cerr << "midhmi " << name << ": error: " << e.what() << "\n";
      return 2;
    } catch (const midhmi::ConfigError& e) {
      std::cerr << "midhmi " << name << ": error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "midhmi " << name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "midhmi: unknown command '" << name << "'\n";
  print_usage(std::cerr);
  return 2;
}
