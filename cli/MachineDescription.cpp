#include "cli/MachineDescription.hpp"

#include <fstream>
#include <thread>

namespace jamsweep::cli {

std::string machineDescription() {
    std::ifstream in("/proc/cpuinfo");
    std::string line, model;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
            model = line.substr(line.find(':') + 1);
            model.erase(0, model.find_first_not_of(" \t"));
            break;
        }
    const unsigned cpus = std::thread::hardware_concurrency();
    if (model.empty() && cpus == 0) return "";
    return (model.empty() ? std::string("unknown processor") : model) + ", " +
           std::to_string(cpus) + (cpus == 1 ? " CPU" : " CPUs");
}

} // namespace jamsweep::cli
