// curtain: the command line is command_line.hpp's.
#include "command_line.hpp"

int main(int argc, char** argv) { return curtain::app::run_command_line(argc, argv, CURTAIN_VERSION_TEXT); }
