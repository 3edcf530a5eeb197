// rcap-merge: joins the shard files of one run (rcap-plan --shard, rcap-evaluate --shard) into the
// plans or outcomes file the unsharded run would have written (docs/SCALE.md).
#include <cstdio>

#include "planner/base/cli.h"
#include "planner/base/utf8.h"
#include "planner/io/merge.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-merge", argc, argv, [&] {
    std::string out;
    std::vector<std::string> inputs;
    po::options_description desc(
        "Usage: rcap-merge --out FILE SHARD...\n"
        "Joins all N shard files of one run (plans or outcomes, in any order) into FILE, equal to the unsharded "
        "run's.\nOptions");
    desc.add_options()("help,h", "show this help")("out", po::value(&out)->required(),
                                                   "merged file (written to OUT.tmp, then renamed)")(
        "shard", po::value(&inputs), "a shard file (also positional)");
    po::variables_map vm;
    if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm, "shard")) return rcap::cli::kExitOk;
    if (inputs.empty()) throw po::error("no shard files given (rcap-merge --out FILE SHARD...)");
    std::vector<std::pair<std::string, std::string>> named;
    for (const std::string& in : inputs) named.push_back({"shard", in});
    rcap::cli::CheckOutputPath("--out", out, named);
    std::string command_line;
    for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + rcap::SanitizeUtf8(argv[i]);
    const rcap::MergeSummary m = rcap::MergeShardFiles(inputs, out, command_line);
    std::printf("merged %lld shards: %lld %s; wrote %s\n", static_cast<long long>(m.shards),
                static_cast<long long>(m.items), m.kind == "plans" ? "trajectories" : "executions", out.c_str());
    return rcap::cli::kExitOk;
  });
}
