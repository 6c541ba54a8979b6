// sc_jam's configuration: the table of keys (config_keys.cpp) drives parsing, the default
// config, its documentation (--print-default-config, --help) and the reference table of
// docs/config_reference.md; the checks are in config_checks.cpp.

#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

#include "config_keys.hpp"

namespace scjam
{
using namespace config_detail;

namespace
{

std::size_t edit_distance(std::string const& a, std::string const& b)
{
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
    {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

// Nearest known name to `word` among `candidates` (empty if nothing is close).
std::string nearest(std::string const& word, std::vector<std::string> const& candidates)
{
    std::string best;
    std::size_t bd = std::numeric_limits<std::size_t>::max();
    for (auto const& c : candidates)
    {
        std::size_t const d = edit_distance(word, c);
        if (d < bd)
        {
            bd = d;
            best = c;
        }
    }
    std::size_t const limit = std::max<std::size_t>(2, word.size() / 3);
    return bd <= limit ? best : std::string();
}

void check_type(Key const& k, json const& v)
{
    bool ok = false;
    switch (k.type)
    {
    case Type::integer:
        if (v.is_number_integer())
            ok = !(k.name == std::string("seed") && v.is_number_integer() && !v.is_number_unsigned() &&
                   v.get<long long>() < 0);
        else if (v.is_number_float())
        {
            double const d = v.get<double>();
            ok = std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15;
        }
        if (!ok)
            fail(k.path(), v, std::string("must be an integer") + (k.name == std::string("seed") ? " >= 0" : ""));
        break;
    case Type::real:
        if (!v.is_number() || !std::isfinite(v.get<double>()))
            fail(k.path(), v, "must be a finite number");
        break;
    case Type::string:
        if (!v.is_string())
            fail(k.path(), v, "must be a string");
        // a C string ends at a NUL: a path "a\0b" would write "a" and report "a\0b"
        if (v.get_ref<std::string const&>().find('\0') != std::string::npos)
            fail(k.path(), v, "must not contain a NUL character (\\u0000)");
        break;
    case Type::boolean:
        if (!v.is_boolean())
            fail(k.path(), v, "must be true or false");
        break;
    }
}

json integral(json const& v)
{
    if (v.is_number_float())
        return json(static_cast<long long>(v.get<double>()));
    return v;
}

// A config is a few KB and a few levels deep. A bound on both, checked on the text before
// nlohmann parses it: 70,000 levels overflowed the stack (SIGSEGV), and a deep "_doc" cost
// memory and file space with the square of its depth. Strings are skipped (a bracket in one
// counts for nothing).
void check_shape(std::string const& text, std::string const& origin)
{
    if (text.size() > kMaxConfigBytes)
        throw ConfigError(origin + ": the config is " + std::to_string(text.size()) + " bytes, more than the " +
                          std::to_string(kMaxConfigBytes) + " a config may have");
    int depth = 0;
    bool in_string = false, escaped = false;
    for (std::size_t i = 0; i < text.size(); ++i)
    {
        char const c = text[i];
        if (in_string)
        {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                in_string = false;
        }
        else if (c == '"')
            in_string = true;
        else if (c == '{' || c == '[')
        {
            if (++depth > kMaxConfigDepth)
                throw ConfigError(origin + ": the JSON is nested more than " + std::to_string(kMaxConfigDepth) +
                                  " levels deep (at byte " + std::to_string(i) + "): a config is a few levels deep");
        }
        else if (c == '}' || c == ']')
            --depth;
    }
}

// Parse with the shape bound and no duplicate keys (JSON lets the last one win silently:
// {"scene":{"n":64,"n":512}} was 512 rods). `what` prefixes the parser's own message.
json parse_checked(std::string const& text, std::string const& origin, std::string const& what)
{
    check_shape(text, origin);
    struct Frame
    {
        bool object = false;
        std::set<std::string> keys;
        std::string key; // the latest key of this object
    };
    std::vector<Frame> frames;
    json::parser_callback_t const cb = [&](int, json::parse_event_t ev, json& parsed) {
        using E = json::parse_event_t;
        if (ev == E::object_start || ev == E::array_start)
            frames.push_back({ev == E::object_start, {}, {}});
        else if ((ev == E::object_end || ev == E::array_end) && !frames.empty())
            frames.pop_back();
        else if (ev == E::key && !frames.empty())
        {
            std::string const k = parsed.get<std::string>();
            if (!frames.back().keys.insert(k).second)
            {
                std::string path;
                for (std::size_t f = 0; f + 1 < frames.size(); ++f)
                    if (frames[f].object)
                        path += frames[f].key + ".";
                throw ConfigError(origin + ": key \"" + path + k +
                                  "\" given twice (JSON would keep the last silently): give it once");
            }
            frames.back().key = k;
        }
        return true;
    };
    try
    {
        return json::parse(text, cb);
    }
    catch (json::exception const& e) // a parse error, or a number beyond a double (out_of_range)
    {
        std::string w = e.what();
        auto const p = w.find("] ");
        throw ConfigError(what + (p == std::string::npos ? w : w.substr(p + 2)));
    }
}

} // namespace


namespace
{

json resolved_json(Settings const& s)
{
    json j = json::object();
    for (auto const& k : keys())
        j[k.section][k.name] = k.get(s);
    return j;
}

Settings default_settings()
{
    Settings s;
    for (auto const& k : keys())
        k.set(s, k.def);
    return s;
}

} // namespace

ParsedConfig parse_config(std::string const& text, std::string const& origin)
{
    json const in = parse_checked(text, origin, origin + ": not valid JSON: ");
    if (!in.is_object())
        throw ConfigError(origin + ": the config must be a JSON object, got " + show(in));
    Settings s = default_settings();
    auto const secs = sections();
    std::vector<std::string> all_paths;
    for (auto const& k : keys())
        all_paths.push_back(k.path());
    for (auto it = in.begin(); it != in.end(); ++it)
    {
        std::string const sec = it.key();
        if (sec == "_doc")
            continue;
        if (std::find(secs.begin(), secs.end(), sec) == secs.end())
        {
            std::string hint = nearest(sec, secs);
            if (hint.empty())
            {
                // a key put at the top level by mistake?
                for (auto const& k : keys())
                    if (sec == k.name)
                        hint = k.path();
            }
            throw ConfigError("unknown section \"" + sec + "\"" +
                              (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
        }
        if (!it.value().is_object())
            fail(sec, it.value(), "a section must be a JSON object");
        for (auto kt = it.value().begin(); kt != it.value().end(); ++kt)
        {
            std::string const name = kt.key();
            if (name == "_doc" || (name.size() > 5 && name.compare(name.size() - 5, 5, "__doc") == 0))
                continue;
            Key const* key = nullptr;
            std::vector<std::string> here;
            for (auto const& k : keys())
                if (sec == k.section)
                {
                    here.push_back(k.name);
                    if (name == k.name)
                        key = &k;
                }
            if (!key)
            {
                std::string hint = nearest(name, here);
                if (!hint.empty())
                    hint = sec + "." + hint;
                else
                {
                    std::vector<std::string> names;
                    for (auto const& k : keys())
                        names.push_back(k.name);
                    std::string const other = nearest(name, names);
                    for (auto const& k : keys())
                        if (!other.empty() && other == k.name)
                            hint = k.path();
                }
                throw ConfigError("unknown key \"" + sec + "." + name + "\"" +
                                  (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
            }
            check_type(*key, kt.value());
            key->set(s, key->type == Type::integer ? integral(kt.value()) : kt.value());
        }
    }
    validate_settings(s);
    ParsedConfig pc;
    pc.settings = s;
    pc.given = in.dump(); // one line: indented, a deep "_doc" grew with the square of its depth
    pc.resolved = resolved_json(s).dump(2);
    return pc;
}


std::string resolved_config(Settings const& s) { return resolved_json(s).dump(2); }

std::string default_config(bool with_doc)
{
    json j = resolved_json(default_settings());
    if (with_doc)
    {
        j["_doc"] = "sc_jam config. Every key is optional (missing keys take these defaults); unknown keys are "
                    "errors. \"_doc\" objects and \"*__doc\" keys are ignored.";
        for (auto const& k : keys())
            j[k.section]["_doc"][k.name] = k.doc;
    }
    return j.dump(2);
}

std::string config_reference_markdown()
{
    std::ostringstream os;
    os << "| key | type | default | meaning |\n|---|---|---|---|\n";
    for (auto const& k : keys())
        os << "| `" << k.path() << "` | " << type_name(k.type) << " | `" << k.def.dump() << "` | " << k.doc << " |\n";
    return os.str();
}

std::string config_reference_text()
{
    std::ostringstream os;
    os << "Config keys (JSON object of sections; every key optional):\n";
    for (auto const& k : keys())
        os << "  " << k.path() << " (" << type_name(k.type) << ", default " << k.def.dump() << ")\n      " << k.doc
           << "\n";
    return os.str();
}

} // namespace scjam

namespace scjam
{

ProtocolList parse_protocol_list(std::string const& text, std::string const& field)
{
    return parse_protocols(text, field);
}

std::vector<double> parse_target_list(std::string const& text, std::string const& field)
{
    return parse_targets(text, field);
}

std::string target_list_text(std::vector<double> const& targets) { return targets_string(targets); }

ParsedConfig parse_config_over_stored(std::string const& stored_resolved, std::string const& overrides,
                                      std::string const& origin)
{
    json merged = parse_checked(stored_resolved, origin + ": the stored config",
                                origin + ": the stored config is not valid JSON: ");
    if (merged.is_object() && merged.contains("pressure") && merged["pressure"].is_object())
        merged["pressure"]["targets"] = ""; // the search that made the file is not run again
    if (!overrides.empty())
    {
        json const o = parse_checked(overrides, "the config given with --from",
                                     "the config given with --from is not valid JSON: ");
        if (!o.is_object())
            throw ConfigError("the config given with --from must be a JSON object");
        for (auto const& [section, value] : o.items())
            if (section != "protocol" && section != "pressure" && section != "output" && section != "execution")
                throw ConfigError(section + ": with --from only the protocol, pressure, output and execution sections may be "
                                            "given (the packing's model and run come from the file)");
        merged.merge_patch(o);
    }
    return parse_config(merged.dump(), origin);
}

} // namespace scjam
