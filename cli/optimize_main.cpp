// eelab-optimize: `eelab optimize` as a program of its own (cli/sibling_program.hpp), which eelab
// runs.
#include "cli/commands.hpp"

int main(int argc, char** argv) { return eelab::cli::optimize_command({argv + 1, argv + argc}); }
