#include "bench/print_figures.h"

#include <iostream>

namespace gymrpc::bench {

int PrintFigures(const std::string& program, const std::vector<FigureFunction>& figures) {
  for (const FigureFunction& compute : figures) {
    absl::StatusOr<Figure> figure = compute();
    if (!figure.ok()) {
      std::cerr << program << ": " << figure.status() << "\n";
      return 1;
    }
    // Flushed: scripts/bench and the smoke test read the lines of a run that fails later.
    std::cout << FigureToJson(*figure) << std::endl;
  }
  return 0;
}

}  // namespace gymrpc::bench
