// The JSON API without the sockets: request validation, one call of the
// shared Compiler, the answer as JSON.
#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "nlbtc/server.hpp"
#include "server_internal.hpp"

namespace nlbtc {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxJsonDepth = 16;  // a request is one flat object; anything deeper is not one

ApiResponse json_response(int status, const json& body) {
  // replace: a message may echo bytes that are not UTF-8 (a file name); never throw while answering.
  return {status, body.dump(-1, ' ', false, json::error_handler_t::replace) + "\n"};
}

// Calls visit(c) for each character of `text` outside "..." strings
// (backslash escapes inside them skipped); stops when visit returns false.
template <class Visit>
void for_each_outside_strings(std::string_view text, Visit visit) {
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (!visit(c)) {
      return;
    }
  }
}

// How deep [ and { nest; stops counting once past `limit`.
std::size_t json_depth(std::string_view body, std::size_t limit) {
  std::size_t depth = 0, deepest = 0;
  for_each_outside_strings(body, [&](char c) {
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    else if ((c == ']' || c == '}') && depth > 0) --depth;
    return deepest <= limit;
  });
  return deepest;
}

bool is_json_content_type(std::string_view content_type) {
  std::string lower(content_type.substr(0, content_type.find(';')));
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  while (!lower.empty() && lower.back() == ' ') lower.pop_back();
  return lower == "application/json";
}

std::string_view trimmed(std::string_view line) {
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
}

// Lines the text stage compiles: not blank, not a # comment.
std::size_t command_count(std::string_view text) {
  std::size_t count = 0;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    const std::string_view line = trimmed(text.substr(0, end));
    if (!line.empty() && line.front() != '#') ++count;
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return count;
}

// Top-level forms of an LF: parentheses that open at depth 0.
std::size_t form_count(std::string_view lf) {
  std::size_t count = 0, depth = 0;
  for_each_outside_strings(lf, [&](char c) {
    if (c == '(' && depth++ == 0) ++count;
    else if (c == ')' && depth > 0) --depth;
    return true;
  });
  return count;
}

const char* severity_name(Severity severity) {
  switch (severity) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
  }
  return "error";
}

json diagnostic_json(const Diagnostic& d, const std::string& input_name) {
  const bool in_input = !d.file.known() || d.file.name() == input_name;
  json out = {{"severity", severity_name(d.severity)},
              {"line", d.range.begin.line},
              {"col", d.range.begin.column},
              {"end_line", d.range.end.line},
              {"end_col", d.range.end.column},
              {"message", d.message},
              {"in_input", in_input}};
  if (!in_input) {
    // A note into text the client never sent (the LF decoded from a command): quote its line.
    out["source_name"] = d.file.name();
    out["source_line"] = std::string(d.file.line(d.range.begin.line));
  }
  json fixes = json::array();
  if (in_input) {
    for (const server::Fix& fix : server::suggested_fixes(d, d.file.known() ? d.file.line(d.range.begin.line) : ""))
      fixes.push_back({{"line", fix.line},
                       {"col", fix.column},
                       {"end_col", fix.end_column},
                       {"replacement", fix.replacement},
                       {"label", fix.label}});
  }
  out["fixes"] = std::move(fixes);
  return out;
}

ApiResponse request_error(int status, const std::string& message) {
  return json_response(status, {{"ok", false}, {"error", message}});
}

struct Request {
  bool lf = false;
  std::string source;
  CompilerOptions options;
};

// The request's 4xx answer, or nullopt and `request` filled in.
std::optional<ApiResponse> read_request(const json& body, const Compiler& compiler, const ServerOptions& limits, Request& request) {
  if (!body.is_object()) return request_error(400, "the body must be a JSON object such as {\"text\": \"find the red buoy\"}");
  static constexpr std::string_view kFields[] = {"text", "lf", "format", "beam", "keep_going"};
  for (const auto& [key, value] : body.items()) {
    if (std::find(std::begin(kFields), std::end(kFields), key) == std::end(kFields))
      return request_error(400, "unknown field \"" + key + "\" (expected text or lf, and optionally format, beam, keep_going)");
  }
  const bool has_text = body.contains("text"), has_lf = body.contains("lf");
  if (has_text == has_lf) return request_error(400, "give exactly one of \"text\" (commands) and \"lf\" (logical forms)");
  request.lf = has_lf;
  const json& source = body.at(has_lf ? "lf" : "text");
  if (!source.is_string()) return request_error(400, std::string("\"") + (has_lf ? "lf" : "text") + "\" must be a string");
  request.source = source.get<std::string>();
  const std::size_t count = has_lf ? form_count(request.source) : command_count(request.source);
  if (count > limits.max_commands)
    return request_error(413, std::to_string(count) + (has_lf ? " forms" : " commands") + " in one request; at most " +
                                  std::to_string(limits.max_commands) + " are allowed (send the rest in another request)");

  request.options = compiler.options();
  request.options.load_model = !has_lf;
  if (body.contains("format")) {
    const json& format = body.at("format");
    if (format == "v4") request.options.format = XmlFormat::V4;
    else if (format == "v3") request.options.format = XmlFormat::V3;
    else return request_error(400, "\"format\" must be \"v4\" or \"v3\"");
  }
  if (body.contains("beam")) {
    const json& beam = body.at("beam");
    const std::string range = std::to_string(CompilerOptions::kMinBeam) + ".." + std::to_string(CompilerOptions::kMaxBeam);
    if (!beam.is_number_integer()) return request_error(400, "\"beam\" must be an integer " + range);
    const long long width = beam.is_number_unsigned() ? static_cast<long long>(std::min<std::uint64_t>(
                                                            beam.get<std::uint64_t>(), 1'000'000))
                                                      : beam.get<long long>();
    if (width < CompilerOptions::kMinBeam || width > CompilerOptions::kMaxBeam)
      return request_error(400, "\"beam\" must be an integer " + range + " (got " + beam.dump() + ")");
    request.options.beam = static_cast<int>(width);
  }
  if (body.contains("keep_going")) {
    if (!body.at("keep_going").is_boolean()) return request_error(400, "\"keep_going\" must be true or false");
    request.options.keep_going = body.at("keep_going").get<bool>();
  }
  return std::nullopt;
}

}  // namespace

namespace server {

ApiResponse error_response(int status, const std::string& message) { return request_error(status, message); }

}  // namespace server

ApiResponse api_compile(const Compiler& compiler, const ServerOptions& options, std::string_view content_type,
                        std::string_view body) {
  if (!is_json_content_type(content_type))
    return request_error(415, "Content-Type must be application/json (got \"" +
                                  std::string(content_type.substr(0, 100)) + "\")");
  if (body.size() > options.max_body_bytes)
    return request_error(413, "the body is " + std::to_string(body.size()) + " bytes; at most " +
                                  std::to_string(options.max_body_bytes) + " are allowed");
  if (json_depth(body, kMaxJsonDepth) > kMaxJsonDepth)
    return request_error(400, "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) +
                                  " levels; a request is one object of strings, numbers and booleans");
  json parsed;
  const auto without_prefix = [](std::string message) {
    // "[json.exception.parse_error.101] parse error at line 1, ..." -> "parse error at line 1, ..."
    if (const auto close = message.find("] "); message.starts_with("[json.exception") && close != std::string::npos)
      message.erase(0, close + 2);
    return message;
  };
  try {
    parsed = json::parse(body);
  } catch (const json::parse_error& e) {
    return request_error(400, "the body is not valid JSON (UTF-8): " + without_prefix(e.what()));
  } catch (const json::exception& e) {  // out_of_range: a number such as 1e400
    return request_error(400, "a number in the body is out of range: " + without_prefix(e.what()));
  }
  Request request;
  if (std::optional<ApiResponse> refused = read_request(parsed, compiler, options, request)) return *refused;
  if (!request.lf && compiler.model_path().empty())
    return request_error(400, "this server was started without a model; send \"lf\" instead of \"text\"");

  const Compiler chosen = compiler.with_options(request.options);
  const std::string input_name = "input";
  const CompileResult result =
      request.lf ? chosen.compile_lf(request.source, input_name) : chosen.compile_text(request.source, input_name);

  json diagnostics = json::array();
  for (const Diagnostic& d : result.diagnostics.all()) diagnostics.push_back(diagnostic_json(d, input_name));
  json out = {{"ok", result.ok()},
              {"forms", result.forms},
              {"xml", result.xml},
              {"lf", result.lf},
              {"text", result.text},
              {"tree", result.has_output() ? server::tree_from_xml(result.xml) : json(nullptr)},
              {"diagnostics", std::move(diagnostics)},
              {"rendered", result.rendered_diagnostics()}};
  return json_response(200, out);
}

ApiResponse api_schema(const Compiler& compiler) {
  const Schema& schema = compiler.schema();
  json actions = json::array();
  for (const ActionSpec& action : schema.actions()) {
    json ports = json::array();
    for (const PortSpec& port : action.ports) {
      json p = {{"name", port.name},
                {"lf", port.lf_name},
                {"type", to_string(port.type)},
                {"required", port.required},
                {"description", port.description}};
      p["default"] = port.default_value ? json(*port.default_value) : json(nullptr);
      p["unit"] = port.unit ? json(std::string(port.unit->name)) : json(nullptr);
      p["axis"] = port.axis ? json(to_string(*port.axis)) : json(nullptr);
      ports.push_back(std::move(p));
    }
    actions.push_back({{"id", action.node_id},
                       {"lf", action.lf_name},
                       {"description", action.description},
                       {"min_params", action.min_params},
                       {"ports", std::move(ports)}});
  }
  return json_response(200, {{"frame", to_string(schema.frame())}, {"actions", std::move(actions)}});
}

}  // namespace nlbtc
