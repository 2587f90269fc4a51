#include "src/plot.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace taskff {

bool GnuplotAvailable() {
  static const bool available = std::system("gnuplot --version > /dev/null 2>&1") == 0;
  return available;
}

bool Plot(const std::string& dir, const std::string& name, const std::string& script, int width,
          int height) {
  if (!GnuplotAvailable()) {
    std::fprintf(stderr, "taskff: gnuplot not found: %s.png not drawn (install gnuplot-nox)\n", name.c_str());
    return false;
  }
  const std::string gp = dir + "/" + name + ".gp";
  {
    std::ofstream out(gp);
    // noenhanced: names such as best_fit are printed as they are, not with subscripts.
    out << "set terminal pngcairo noenhanced size " << width << "," << height << " font 'Sans,11'\n"
        << "set output '" << name << ".png.tmp'\n"
        << "set datafile separator ','\n"
        << script << "\nunset output\n";
    if (!out) {
      std::fprintf(stderr, "taskff: cannot write %s\n", gp.c_str());
      return false;
    }
  }
  const std::string cmd = "cd '" + dir + "' && gnuplot '" + name + ".gp' 2> '" + name +
                          ".gp.log' && mv -f '" + name + ".png.tmp' '" + name + ".png' && rm -f '" +
                          name + ".gp.log'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "taskff: gnuplot failed on %s (see %s.gp.log)\n", gp.c_str(), name.c_str());
    return false;
  }
  return true;
}

}  // namespace taskff
