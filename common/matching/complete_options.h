#pragma once
// The command-line options of pfc-complete's verification
// (matching/verification.h) and choice among kernels (matching/selection.h),
// in the order its help lists them.
#include <CLI/CLI.hpp>

#include "matching/selection.h"
#include "matching/verification.h"

namespace pfc {

void add_verification_options(CLI::App& app, VerificationParams& params);  // --verify, --verify-*
void add_selection_options(CLI::App& app, SelectionParams& params);  // --select, --threads, --select-margin, --scale,
                                                                     // --resolve-*

}  // namespace pfc
