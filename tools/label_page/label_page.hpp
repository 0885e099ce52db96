// The labelling page's files (tools/label_page/*.html, .js, .css), embedded at build time.
#pragma once

#include "vqgrasp/label/label_api.hpp"

namespace vqgrasp::tools {

label::Page label_page();

}  // namespace vqgrasp::tools
