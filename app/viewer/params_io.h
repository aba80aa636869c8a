// SPDX-License-Identifier: MIT
// ViewerParams as a map of named values: what the settings (QSettings) and session files (JSON)
// store, written once. Unknown or malformed values keep their defaults.
#pragma once

#include "viewer_state.h"

#include <QVariantMap>

namespace gics::viewer {

QVariantMap params_to_map(const ViewerParams& params);
ViewerParams params_from_map(const QVariantMap& map);

}  // namespace gics::viewer
