// `fsidoe surrogate fit`: fits every surrogate member and their PRESS-weighted average on a CSV table.
#pragma once

namespace CLI {
class App;
}

namespace fsidoe::cli {

/// Adds `surrogate fit DATA.csv --inputs a,b --output y [--log a,b] [--members ...] [--best k]
/// [--predict POINTS.csv] [--json]` to app. On bad input it prints `error: <message>` on stderr and
/// throws CLI::RuntimeError(2), so that app.exit() returns 2.
void add_surrogate_command(CLI::App& app);

}  // namespace fsidoe::cli
