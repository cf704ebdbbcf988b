// rigd — the SoilRig acquisition daemon. See daemon.hpp and the top-level README.md.
#include "daemon.hpp"

int main(int argc, char** argv) { return rig::rigd::rigd_main(argc, argv); }
