#pragma once
// The table of sc_jam's config keys (config_keys.cpp): for each key its section, name, type,
// default (read from a default Settings), documentation, and how it sets and reads Settings.
// Shared by the parser (config.cpp) and the checks (config_checks.cpp); not sc_jam's interface
// (that is config.hpp).

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config.hpp"

namespace scjam::config_detail
{

using json = nlohmann::ordered_json;

enum class Type
{
    integer,
    real,
    string,
    boolean
};

char const* type_name(Type t);

struct Key
{
    char const* section;
    char const* name;
    Type type;
    json def;
    char const* doc;
    std::function<void(Settings&, json const&)> set;
    std::function<json(Settings const&)> get;
    std::string path() const { return std::string(section) + "." + name; }
};

// Every key, in the order of the default config.
std::vector<Key> const& keys();
// The sections, in that order.
std::vector<std::string> sections();

// protocol.run's syntax ("bulk,shear"); `field` names it in messages.
ProtocolList parse_protocols(std::string const& text, std::string const& field);
std::string protocols_string(ProtocolList const& v); // its inverse

// pressure.targets' syntax (config_keys.cpp); `field` names it in messages.
std::vector<double> parse_targets(std::string const& text, std::string const& field);
std::string targets_string(std::vector<double> const& v);

// A value for a message (JSON, cut at 60 characters).
std::string show(json const& v);
// Throws ConfigError "<field> = <value>: <why>".
[[noreturn]] void fail(std::string const& field, json const& value, std::string const& why);

} // namespace scjam::config_detail
