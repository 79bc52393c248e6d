#pragma once
// XML model text -> CompiledModel (docs/model-format.md). Every problem is
// reported as a Diagnostic naming file, line, element and attribute; all of
// them are collected before returning.
#include <string>
#include <string_view>

#include "common/core/result.hpp"
#include "common/model/model.hpp"

namespace strider {

// `source_name` is used in diagnostics (normally the file path).
Result<CompiledModel> load_model_text(std::string_view xml_text, std::string source_name);

// Reads the file and compiles it; a missing or unreadable file is a diagnostic.
Result<CompiledModel> load_model_file(const std::string& path);

}  // namespace strider
