// `tristereo scene`: synthetic trinocular + polarisation scenes with exact ground truth.
//   tristereo scene --preset NAME [--seed S] --out DIR [--width W] [--height H] [--threads N]
//                   [--baseline-ratio R]          # vertical / horizontal baseline, default 1
//   tristereo scene --all --out DIR [...]         # the standard set, one sub-folder per scene
//   tristereo scene --list
//   tristereo scene --help                        # every option with its default and range
// Errors: one line `tristereo: <message>` on stderr, exit status 2, nothing written.
#pragma once

#include <string>
#include <vector>

namespace tristereo {
namespace tool {

int cmd_scene(const std::vector<std::string>& args);

}  // namespace tool
}  // namespace tristereo
