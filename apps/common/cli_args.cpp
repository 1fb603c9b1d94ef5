#include "apps/common/cli_args.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cheetah {
namespace apps {

std::optional<double> parse_finite_double(const std::string& text) {
    if (text.empty()) return std::nullopt;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::string lcm_url_problem(const std::string& url) {
    static const char* const kProviders[] = {"udpm://", "memq://", "file://", "tcpq://"};
    bool known = false;
    for (const char* p : kProviders) known = known || url.rfind(p, 0) == 0;
    if (!known) return "unknown LCM provider (use udpm://, memq://, file:// or tcpq://)";
    if (url.rfind("udpm://", 0) == 0) {
        const std::string rest = url.substr(7);
        if (rest.empty() || rest[0] == '?') return "udpm URL needs an address, e.g. " + std::string(kDefaultLcmUrl);
        const auto ttl = url.find("ttl=");
        if (ttl != std::string::npos) {
            const auto end = url.find('&', ttl);
            const std::string t = url.substr(ttl + 4, end == std::string::npos ? std::string::npos : end - ttl - 4);
            const auto v = parse_finite_double(t);
            if (!v || *v != std::floor(*v) || *v < 0 || *v > 255) return "ttl must be an integer 0..255";
        }
    }
    return "";
}

CliArgs::CliArgs(int argc, const char* const* argv) {
    program_ = argc > 0 && argv[0] ? argv[0] : "";
    const auto slash = program_.rfind('/');
    if (slash != std::string::npos) program_ = program_.substr(slash + 1);
    for (int i = 1; i < argc; ++i) args_.emplace_back(argv[i]);
    used_.assign(args_.size(), false);
}

bool CliArgs::flag(const std::string& name) {
    bool found = false;
    for (size_t i = 0; i < args_.size(); ++i) {
        if (used_[i]) continue;
        if (args_[i] == name) {
            used_[i] = true;
            found = true;
        } else if (args_[i].rfind(name + "=", 0) == 0) {
            throw CliError(name + " takes no value");
        }
    }
    return found;
}

std::optional<std::string> CliArgs::value(const std::string& name) {
    std::optional<std::string> out;
    for (size_t i = 0; i < args_.size(); ++i) {
        if (used_[i]) continue;
        if (args_[i] == name) {
            if (i + 1 >= args_.size()) throw CliError(name + " needs a value");
            used_[i] = used_[i + 1] = true;
            out = args_[i + 1];
            ++i;
        } else if (args_[i].rfind(name + "=", 0) == 0) {
            used_[i] = true;
            out = args_[i].substr(name.size() + 1);
        }
    }
    return out;
}

double CliArgs::checked_number(const std::string& name, const std::string& text, double min, double max) const {
    const auto v = parse_finite_double(text);
    if (!v) throw CliError(name + ": '" + text + "' is not a finite number");
    if (*v < min || *v > max) {
        throw CliError(name + ": " + text + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return *v;
}

double CliArgs::number(const std::string& name, double fallback, double min, double max) {
    const auto text = value(name);
    return text ? checked_number(name, *text, min, max) : fallback;
}

long CliArgs::integer(const std::string& name, long fallback, long min, long max) {
    const auto text = value(name);
    if (!text) return fallback;
    const auto v = parse_finite_double(*text);
    if (!v || *v != std::floor(*v)) throw CliError(name + ": '" + *text + "' is not an integer");
    if (*v < static_cast<double>(min) || *v > static_cast<double>(max)) {
        throw CliError(name + ": " + *text + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return static_cast<long>(*v);
}

std::vector<std::string> CliArgs::values(const std::string& name) {
    std::vector<std::string> out;
    for (size_t i = 0; i < args_.size(); ++i) {
        if (used_[i]) continue;
        if (args_[i] == name) {
            if (i + 1 >= args_.size()) throw CliError(name + " needs a value");
            used_[i] = used_[i + 1] = true;
            out.push_back(args_[i + 1]);
            ++i;
        } else if (args_[i].rfind(name + "=", 0) == 0) {
            used_[i] = true;
            out.push_back(args_[i].substr(name.size() + 1));
        }
    }
    return out;
}

std::string CliArgs::choice(const std::string& name, const std::string& fallback,
                            const std::vector<std::string>& allowed) {
    const auto text = value(name);
    if (!text) return fallback;
    for (const auto& a : allowed)
        if (*text == a) return a;
    std::string list;
    for (size_t i = 0; i < allowed.size(); ++i) list += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + allowed[i];
    throw CliError(name + ": '" + *text + "' is not one of " + list);
}

std::optional<double> CliArgs::optional_number(const std::string& name, double bare, double min, double max) {
    std::optional<double> out;
    for (size_t i = 0; i < args_.size(); ++i) {
        if (used_[i]) continue;
        if (args_[i] == name) {
            used_[i] = true;
            if (i + 1 < args_.size() && !used_[i + 1] && args_[i + 1].rfind('-', 0) != 0) {
                used_[i + 1] = true;
                out = checked_number(name, args_[i + 1], min, max);
                ++i;
            } else {
                out = bare;
            }
        } else if (args_[i].rfind(name + "=", 0) == 0) {
            used_[i] = true;
            out = checked_number(name, args_[i].substr(name.size() + 1), min, max);
        }
    }
    return out;
}

std::optional<std::string> CliArgs::last_flag_of(const std::vector<std::string>& names) {
    std::optional<std::string> out;
    for (size_t i = 0; i < args_.size(); ++i) {
        if (used_[i]) continue;
        for (const auto& n : names) {
            if (args_[i] == n) {
                used_[i] = true;
                out = n;
            } else if (args_[i].rfind(n + "=", 0) == 0) {
                throw CliError(n + " takes no value");
            }
        }
    }
    return out;
}

std::optional<std::string> CliArgs::lcm_url_value(const std::string& name) {
    const std::optional<std::string> url = value(name);
    if (!url) return std::nullopt;
    const std::string problem = lcm_url_problem(*url);
    if (!problem.empty()) throw CliError(name + " '" + *url + "': " + problem);
    return url;
}

std::string CliArgs::lcm_url() { return lcm_url_value("--lcm-url").value_or(kDefaultLcmUrl); }

std::string CliArgs::plant_url(const std::string& bus) { return lcm_url_value("--plant-url").value_or(bus); }

void CliArgs::finish() const {
    for (size_t i = 0; i < args_.size(); ++i) {
        if (!used_[i]) throw CliError("unknown argument '" + args_[i] + "' (see --help)");
    }
}

bool help_requested(int argc, const char* const* argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i] ? argv[i] : "";
        if (a == "--help" || a == "-h") return true;
    }
    return false;
}

int usage_error(const std::string& program, const std::string& message, const std::string& usage) {
    std::fprintf(stderr, "%s: %s\n%s", program.c_str(), message.c_str(), usage.c_str());
    if (!usage.empty() && usage.back() != '\n') std::fputc('\n', stderr);
    return 2;
}

}  // namespace apps
}  // namespace cheetah
