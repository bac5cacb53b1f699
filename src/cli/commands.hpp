#pragma once
// The CLI's subcommands; each lives in its own file and is listed in main.cpp.
namespace midhmi::cli {
int run_pose(int argc, char** argv);
int run_calibrate(int argc, char** argv);
int run_eval_pose(int argc, char** argv);
int run_infer(int argc, char** argv);
int run_eval_baselines(int argc, char** argv);
int run_simulate(int argc, char** argv);
int run_import(int argc, char** argv);
int run_probe(int argc, char** argv);
int run_decode(int argc, char** argv);
int run_train(int argc, char** argv);
int run_adapt(int argc, char** argv);
int run_replay(int argc, char** argv);
int run_serve(int argc, char** argv);
int run_report(int argc, char** argv);
int run_demo(int argc, char** argv);
int run_eval_ablation(int argc, char** argv);
int run_eval_transfer(int argc, char** argv);
int run_eval_force(int argc, char** argv);
int run_eval_online(int argc, char** argv);
int run_keygen(int argc, char** argv);
int run_console(int argc, char** argv);
int run_record(int argc, char** argv);
}  // namespace midhmi::cli
