// The JSON helpers, one header for those who use several: the parser and the alias Json
// (json_parse.h), numbers and matrices (json_numbers.h), sealed files (sealed_json.h) and
// the option reader (option_reader.h).
#pragma once

#include "src/io/json_numbers.h"
#include "src/io/json_parse.h"
#include "src/io/option_reader.h"
#include "src/io/sealed_json.h"
