#pragma once
// The readable summary sc_analyze prints on stdout (unless --quiet): one line per packing,
// then the fits per alpha and across alpha. The JSON file is the complete record.

#include <ostream>

#include "report.hpp"

namespace scanalyze
{

void print_summary(std::ostream& out, Analysis const& a, std::string const& output_path);

} // namespace scanalyze
