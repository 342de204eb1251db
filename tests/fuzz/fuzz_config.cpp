// Fuzz target: a --config file read by the programs' command line
// (examples/common/command_line.hpp: the line-by-line check before CLI11,
// then CLI11's own reading), with options of every kind the programs use:
// numbers with units, counts, flags, words from a list, texts, and lists.
//
// The parse may accept the file or refuse it (an exit status); anything
// thrown out of it, or a crash, is a defect.
#include <string>
#include <vector>

#include "../../examples/common/command_line.hpp"
#include "fuzz_input.hpp"

// The commit the programs print; the fuzz target has no build step that writes it.
const char* graindem_programs::git_commit() { return "fuzz"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const graindem::fuzz::input_file in(data, size, ".toml");
  graindem_programs::command_line cli("fuzz_config", "options of every kind");
  cli.set_root(false);  // refusals are not printed
  double length = 0.2, rate = 0;
  std::size_t seed = 1;
  int threads = 0;
  bool plot = false;
  std::string preset = "loose", out = "out";
  std::vector<double> window;
  std::vector<std::int64_t> ids;
  cli.number("--length", length, "a length", "m");
  cli.optional_number("--rate", rate, "a rate", "particles/s");
  cli.count("--seed", seed, "a seed");
  cli.count("--threads", threads, "threads");
  cli.flag("--no-plot", plot, "a flag");
  cli.choice("--preset", preset, {"loose", "medium", "compact"}, "a word");
  cli.text("--out", out, "a folder", "DIR");
  cli.list("--cw-window", window, "two numbers", "A,B", 2);
  cli.list("--tracers", ids, "ids", "ID1,ID2,...");
  std::string config = "--config", path = in.path();
  std::string name = "fuzz_config";
  std::vector<char*> argv{name.data(), config.data(), path.data()};
  (void)cli.parse(int(argv.size()), argv.data());
  return 0;
}
