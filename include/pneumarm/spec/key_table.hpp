#pragma once
// The documentation of every key of the schema, generated from the declarations: the
// table of docs/keys.md (a test holds the file to it; `pneumarm keys` prints it).

#include <string>

namespace pneumarm::spec {

// docs/keys.md: one table per document (robot profile, experiment), one row per key
// with its dotted path, unit, range (and why), default, kind and meaning
std::string KeyTableMarkdown();

}  // namespace pneumarm::spec
