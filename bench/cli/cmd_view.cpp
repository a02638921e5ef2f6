// fingerbench view: the 3-D replay page of a trial folder (bench/replay_page.hpp).
#include <filesystem>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "fingerbench/bench/replay_page.hpp"

namespace fingerbench::cli {

int run_view(int argc, char** argv) {
  ArgParser p("fingerbench view",
              "Write a self-contained HTML page that replays a trial in 3-D (works offline).");
  p.positional("DIR", "trial folder holding replay.bin (written by fingerbench run)");
  p.option("--out", "FILE.html", "the page to write (default DIR/replay.html)", "");
  p.epilog(
      "The page inlines three.js from Debian's libjs-three ($FINGERBENCH_THREE_DIR overrides its\n"
      "directory). Open it from file://; append #t=SECONDS to the URL to start at a time.\n");
  const Args args = p.parse(argc, argv);
  const std::filesystem::path dir = args.get("DIR");
  const std::filesystem::path written = bench::write_replay_page(dir, args.get("--out"));
  std::cout << written.string() << '\n';
  return 0;
}

}  // namespace fingerbench::cli
