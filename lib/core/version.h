// The code's identity.
#pragma once

namespace imaginav {

// The git revision the binaries were built from ("unknown" outside a git checkout).
const char* GitRevision();

}  // namespace imaginav
