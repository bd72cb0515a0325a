// ANSI terminal colours for "ansi" rendering, with the exact escape sequences of Gymnasium's
// gymnasium.utils.colorize, so that our text frames match Gymnasium's byte for byte.
#ifndef GYMRPC_ENVS_RENDER_ANSI_H_
#define GYMRPC_ENVS_RENDER_ANSI_H_

#include <string>

#include "absl/strings/string_view.h"

namespace gymrpc::envs {

enum class AnsiColor { kGray, kRed, kGreen, kYellow, kBlue, kMagenta, kCyan, kWhite, kCrimson };

// "\x1b[<code>[;1]m<text>\x1b[0m": the colour's foreground code (30 + colour), or its
// background code (40 + colour) when highlighted, then ";1" when bold.
std::string Colorize(absl::string_view text, AnsiColor color, bool bold = false,
                     bool highlight = false);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_RENDER_ANSI_H_
