#pragma once
// Subcommands of `kestrel`. Each takes its own arguments (after the verb) and
// returns the process exit status.
#include <string>
#include <vector>

#include "kestrel/context.hpp"
#include "kestrel/params.hpp"

namespace kestrel::cli {

using Args = std::vector<std::string>;

int cmd_run(const Args& args);
int cmd_validate(const Args& args);
int cmd_plugins(const Args& args);
/// `plugins --check NAME`: the conformance suite's cases, a line per contract point; 0 if none broke.
int check_plugin(const std::string& name, Args args);
int cmd_docs(const Args& args);
int cmd_report(const Args& args);
int cmd_compare(const Args& args);
int cmd_campaign(const Args& args);
int cmd_odometry(const Args& args);
int cmd_eval_poses(const Args& args);
int cmd_export_sequence(const Args& args);
int cmd_map(const Args& args);
int cmd_register(const Args& args);
/// Path of kestrel_report.py (source tree or install), "" if missing.
std::string report_script();
/// Writes report.html and PNGs into a recording folder; returns the exit status.
int make_report(const std::string& dir);

/// A parameter schema as JSON (for `plugins --json` and the docs generator).
Json schema_to_json(const ParamSchema& s);

/// Value of "--name V" in args (removing both), or `def`.
std::string take_option(Args& args, const std::string& name, const std::string& def = "");
/// True if "--name" is in args (removing it).
bool take_flag(Args& args, const std::string& name);

}  // namespace kestrel::cli
