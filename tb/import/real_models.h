// The real models of scenes/real/models.csv (Debian's assimp-testmodels), for the tests that
// import them.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli_util.h"

namespace raycross::tb {

struct RealModel {
  std::string name, source, licence;
  int width = 0, height = 0;
};

inline std::vector<RealModel> real_models() {
  std::ifstream is(source_path("scenes/real/models.csv"));
  std::string line;
  std::getline(is, line);  // header
  std::vector<RealModel> out;
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    RealModel m;
    std::string w, h;
    std::getline(ss, m.name, ',');
    std::getline(ss, m.source, ',');
    std::getline(ss, m.licence, ',');
    std::getline(ss, w, ',');
    std::getline(ss, h, ',');
    m.width = std::stoi(w);
    m.height = std::stoi(h);
    out.push_back(m);
  }
  return out;
}

}  // namespace raycross::tb
