// The code's identity.
#pragma once

namespace imaginav {

// The git revision the binaries were built from ("unknown" outside a git checkout). A tree with
// uncommitted or untracked sources is "<revision>-dirty+src.<12 hex>", the hash of its sources'
// contents (cmake/version.cmake), so results of two different uncommitted trees never mix.
const char* GitRevision();

}  // namespace imaginav
