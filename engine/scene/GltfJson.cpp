// A small JSON reader that keeps where each value starts, and the glTF 2.0 rules for the fields the
// loader reads. The reader is recursive, so the depth limit is checked before each descent.
#include "engine/scene/GltfJson.h"

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

namespace shroud::scene {
namespace {

struct Value {
    enum class Kind : uint8_t { Null, Bool, Number, String, Array, Object };
    Kind kind = Kind::Null;
    uint32_t line = 1, column = 1;
    bool boolean = false;
    double number = 0.0;
    std::string text;              // a string's decoded value, or a number as written
    std::vector<Value> items;      // an array's elements, or an object's member values
    std::vector<std::string> keys; // an object's member names, one per item (a vector of pairs would
                                   // need Value complete here)

    const Value* member(std::string_view name) const {
        for (size_t i = 0; i < keys.size(); ++i)
            if (keys[i] == name) return &items[i];
        return nullptr;
    }
};

// ---------------------------------------------------------------------------------------------------
// Reading

class Reader {
  public:
    Reader(std::string_view text, uint32_t max_depth) : text_(text), max_depth_(max_depth) {}

    bool read(Value& root) {
        skip_space();
        if (!value(root, 0)) return false;
        skip_space();
        if (pos_ != text_.size()) return fail("unexpected text after the JSON value");
        return true;
    }
    const JsonProblem& problem() const { return problem_; }

  private:
    bool fail(std::string message) {
        problem_ = {line_, column_, std::move(message)};
        return false;
    }
    bool at_end() const { return pos_ >= text_.size(); }
    char peek() const { return at_end() ? '\0' : text_[pos_]; }
    void advance() {
        if (text_[pos_] == '\n') {
            ++line_, column_ = 1;
        } else {
            ++column_;
        }
        ++pos_;
    }
    void skip_space() {
        while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) advance();
    }
    bool literal(std::string_view word) {
        if (text_.substr(pos_, word.size()) != word) return fail("not a JSON value");
        for (size_t i = 0; i < word.size(); ++i) advance();
        return true;
    }

    bool value(Value& out, uint32_t depth) {
        out.line = line_, out.column = column_;
        // Each value costs about a hundred bytes here: a limit keeps a huge array of numbers from
        // exhausting memory (glTF keeps bulk data in buffers, not in JSON).
        if (++values_ > kMaxValues)
            return fail("the JSON has more than " + std::to_string(kMaxValues) +
                        " values; glTF keeps bulk data in buffers");
        switch (peek()) {
        case '{':
        case '[':
            if (depth + 1 > max_depth_)
                return fail("JSON arrays and objects are nested more than " + std::to_string(max_depth_) +
                            " levels deep");
            return peek() == '{' ? object(out, depth + 1) : array(out, depth + 1);
        case '"':
            out.kind = Value::Kind::String;
            return string(out.text);
        case 't':
            out.kind = Value::Kind::Bool, out.boolean = true;
            return literal("true");
        case 'f':
            out.kind = Value::Kind::Bool;
            return literal("false");
        case 'n':
            return literal("null");
        default:
            if (peek() == '-' || (peek() >= '0' && peek() <= '9')) return number(out);
            return fail(at_end() ? "the JSON text ends early" : "not a JSON value");
        }
    }

    // The items of an array or object whose opening bracket was just read, each read by `item`, with
    // commas between them, up to the closing bracket `close`; `expected` is the error for anything else
    // after an item.
    template <class ReadItem>
    bool items(char close, const char* expected, ReadItem item) {
        skip_space();
        if (peek() == close) return advance(), true;
        for (;;) {
            if (!item()) return false;
            skip_space();
            if (peek() == close) return advance(), true;
            if (peek() != ',') return fail(expected);
            advance();
            skip_space();
        }
    }

    bool object(Value& out, uint32_t depth) {
        out.kind = Value::Kind::Object;
        advance();
        return items('}', "expected ',' or '}' in the object", [&] { return member(out, depth); });
    }

    // One member of an object: its name, a colon and its value.
    bool member(Value& out, uint32_t depth) {
        if (peek() != '"') return fail("expected a member name in quotes");
        std::string key;
        const uint32_t key_line = line_, key_column = column_;
        if (!string(key)) return false;
        // tinygltf's JSON library keeps the last of two equal keys; this check would read the first.
        for (const std::string& other : out.keys)
            if (other == key) {
                problem_ = {key_line, key_column, "the key \"" + key + "\" appears twice in one object"};
                return false;
            }
        skip_space();
        if (peek() != ':') return fail("expected ':' after the member name");
        advance();
        skip_space();
        out.keys.push_back(std::move(key));
        out.items.emplace_back();
        return value(out.items.back(), depth);
    }

    bool array(Value& out, uint32_t depth) {
        out.kind = Value::Kind::Array;
        advance();
        return items(']', "expected ',' or ']' in the array", [&] {
            out.items.emplace_back();
            return value(out.items.back(), depth);
        });
    }

    static int hex(char c) {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    }
    bool hex4(uint32_t& code) {
        code = 0;
        for (int i = 0; i < 4; ++i) {
            const int digit = hex(peek());
            if (at_end() || digit < 0) return fail("expected four hexadecimal digits after \\u");
            code = code * 16 + uint32_t(digit);
            advance();
        }
        return true;
    }
    static void append_utf8(std::string& out, uint32_t code) {
        if (code < 0x80) {
            out += char(code);
        } else if (code < 0x800) {
            out += char(0xC0 | (code >> 6)), out += char(0x80 | (code & 0x3F));
        } else if (code < 0x10000) {
            out += char(0xE0 | (code >> 12)), out += char(0x80 | ((code >> 6) & 0x3F));
            out += char(0x80 | (code & 0x3F));
        } else {
            out += char(0xF0 | (code >> 18)), out += char(0x80 | ((code >> 12) & 0x3F));
            out += char(0x80 | ((code >> 6) & 0x3F)), out += char(0x80 | (code & 0x3F));
        }
    }

    bool string(std::string& out) {
        advance(); // the opening quote
        for (;;) {
            if (at_end()) return fail("the string has no closing quote");
            const char c = peek();
            if (c == '"') return advance(), true;
            if (static_cast<unsigned char>(c) < 0x20) return fail("a control character inside a string");
            if (c != '\\') {
                out += c;
                advance();
                continue;
            }
            advance();
            const char e = peek();
            if (at_end()) return fail("the string has no closing quote");
            advance();
            switch (e) {
            case '"':
            case '\\':
            case '/':
                out += e;
                break;
            case 'b':
                out += '\b';
                break;
            case 'f':
                out += '\f';
                break;
            case 'n':
                out += '\n';
                break;
            case 'r':
                out += '\r';
                break;
            case 't':
                out += '\t';
                break;
            case 'u': {
                uint32_t code = 0;
                if (!hex4(code)) return false;
                if (code >= 0xD800 && code < 0xDC00) { // a surrogate pair
                    uint32_t low = 0;
                    if (peek() != '\\' || text_.substr(pos_ + 1, 1) != "u")
                        return fail("a lone UTF-16 surrogate in a \\u escape");
                    advance(), advance();
                    if (!hex4(low)) return false;
                    if (low < 0xDC00 || low >= 0xE000) return fail("a lone UTF-16 surrogate in a \\u escape");
                    code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
                } else if (code >= 0xDC00 && code < 0xE000) {
                    return fail("a lone UTF-16 surrogate in a \\u escape");
                }
                append_utf8(out, code);
                break;
            }
            default:
                return fail("an unknown escape in a string");
            }
        }
    }

    // -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
    bool number(Value& out) {
        out.kind = Value::Kind::Number;
        const size_t start = pos_;
        const auto digits = [&] {
            const size_t from = pos_;
            while (peek() >= '0' && peek() <= '9') advance();
            return pos_ > from;
        };
        if (peek() == '-') advance();
        if (peek() == '0') {
            advance();
            if (peek() >= '0' && peek() <= '9') return fail("a number with a leading zero");
        } else if (!digits()) {
            return fail("not a JSON number");
        }
        if (peek() == '.') {
            advance();
            if (!digits()) return fail("expected digits after the decimal point");
        }
        if (peek() == 'e' || peek() == 'E') {
            advance();
            if (peek() == '+' || peek() == '-') advance();
            if (!digits()) return fail("expected digits in the exponent");
        }
        out.text = std::string(text_.substr(start, pos_ - start));
        const auto [end, ec] =
            std::from_chars(out.text.data(), out.text.data() + out.text.size(), out.number);
        if (ec == std::errc::result_out_of_range || !std::isfinite(out.number)) {
            problem_ = {out.line, out.column, "the number " + out.text + " is out of range"};
            return false;
        }
        if (ec != std::errc() || end != out.text.data() + out.text.size()) return fail("not a JSON number");
        return true;
    }

    static constexpr size_t kMaxValues = size_t(1) << 22;
    std::string_view text_;
    uint32_t max_depth_;
    size_t values_ = 0;
    size_t pos_ = 0;
    uint32_t line_ = 1, column_ = 1;
    JsonProblem problem_;
};

// ---------------------------------------------------------------------------------------------------
// glTF 2.0 rules, for the fields the loader reads

constexpr double kMaxIndex = 2147483647.0;       // tinygltf keeps indices in an int
constexpr double kMaxWhole = 9007199254740991.0; // 2^53 - 1: every whole number a double holds exactly

std::string describe(const Value& v) {
    switch (v.kind) {
    case Value::Kind::Null:
        return "null";
    case Value::Kind::Bool:
        return v.boolean ? "true" : "false";
    case Value::Kind::Number:
        return v.text;
    case Value::Kind::String: {
        std::string shown = v.text.size() > 40 ? v.text.substr(0, 40) + "..." : v.text;
        return "the string \"" + shown + "\"";
    }
    case Value::Kind::Array:
        return "an array of " + std::to_string(v.items.size());
    case Value::Kind::Object:
        return "an object";
    }
    return "a value";
}

std::string number_text(double x) {
    if (x == kMaxIndex) return "2^31-1";
    if (x == kMaxWhole) return "2^53-1";
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
    return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

class Rules {
  public:
    std::optional<JsonProblem> check(const Value& root) {
        if (root.kind != Value::Kind::Object) {
            fail(root, "the glTF JSON must be an object, found " + describe(root));
            return problem_;
        }
        const std::string top;
        optional_index(root, top, "scene");
        each(root, top, "accessors", [&](const Value& a, const std::string& at) { accessor(a, at); });
        each(root, top, "bufferViews", [&](const Value& v, const std::string& at) { buffer_view(v, at); });
        each(root, top, "buffers", [&](const Value& b, const std::string& at) {
            whole(b, at, "byteLength", 1, kMaxWhole, true);
            if (const Value* uri = b.member("uri"); uri && uri->kind != Value::Kind::String)
                expected(*uri, at + ".uri", "a string");
        });
        each(root, top, "meshes", [&](const Value& m, const std::string& at) { mesh(m, at); });
        each(root, top, "nodes", [&](const Value& n, const std::string& at) { node(n, at); });
        each(root, top, "scenes",
             [&](const Value& s, const std::string& at) { index_array(s, at, "nodes"); });
        each(root, top, "materials", [&](const Value& m, const std::string& at) { material(m, at); });
        return problem_;
    }

  private:
    bool ok() const { return !problem_; }
    void fail(const Value& v, std::string message) {
        if (ok()) problem_ = JsonProblem{v.line, v.column, std::move(message)};
    }
    void expected(const Value& v, const std::string& at, const std::string& what) {
        fail(v, at + ": expected " + what + ", found " + describe(v));
    }
    static std::string join(const std::string& at, std::string_view name) {
        return at.empty() ? std::string(name) : at + "." + std::string(name);
    }

    // `name` in `object`, which must be an object of objects when present.
    template <class Each>
    void each(const Value& object, const std::string& at, std::string_view name, Each&& check_one) {
        const Value* list = object.member(name);
        if (!list || !ok()) return;
        const std::string here = join(at, name);
        if (list->kind != Value::Kind::Array) return expected(*list, here, "an array");
        for (size_t i = 0; i < list->items.size() && ok(); ++i) {
            const std::string item = here + "[" + std::to_string(i) + "]";
            if (list->items[i].kind != Value::Kind::Object)
                return expected(list->items[i], item, "an object");
            check_one(list->items[i], item);
        }
    }
    // A required or optional member that must be an object; null when absent or wrong.
    const Value* object_member(const Value& object, const std::string& at, std::string_view name,
                               bool required) {
        const Value* v = object.member(name);
        if (!v) {
            if (required) fail(object, join(at, name) + " is missing");
            return nullptr;
        }
        if (v->kind != Value::Kind::Object) {
            expected(*v, join(at, name), "an object");
            return nullptr;
        }
        return v;
    }

    // An integer as JSON writes one: tinygltf reads 1.0 or 1e0 in an integer field as absent.
    void whole_value(const Value& v, const std::string& at, double low, double high) {
        const bool number = v.kind == Value::Kind::Number;
        const bool written_whole = number && v.text.find_first_of(".eE") == std::string::npos;
        if (written_whole && v.number >= low && v.number <= high) return;
        const bool whole_but_decimal = number && !written_whole && std::floor(v.number) == v.number;
        fail(v, at + ": expected a whole number from " + number_text(low) + " to " + number_text(high) +
                    ", found " + describe(v) +
                    (whole_but_decimal ? " (write a whole number without a decimal point or exponent)" : ""));
    }
    void whole(const Value& object, const std::string& at, std::string_view name, double low, double high,
               bool required = false) {
        if (const Value* v = object.member(name)) return whole_value(*v, join(at, name), low, high);
        if (required) fail(object, join(at, name) + " is missing");
    }
    void optional_index(const Value& object, const std::string& at, std::string_view name) {
        whole(object, at, name, 0, kMaxIndex);
    }
    void required_index(const Value& object, const std::string& at, std::string_view name) {
        whole(object, at, name, 0, kMaxIndex, true);
    }
    void index_array(const Value& object, const std::string& at, std::string_view name) {
        const Value* list = object.member(name);
        if (!list) return;
        const std::string here = join(at, name);
        if (list->kind != Value::Kind::Array) return expected(*list, here, "an array of indices");
        for (size_t i = 0; i < list->items.size() && ok(); ++i)
            whole_value(list->items[i], here + "[" + std::to_string(i) + "]", 0, kMaxIndex);
    }
    void number(const Value& object, const std::string& at, std::string_view name, double low, double high) {
        const Value* v = object.member(name);
        if (!v) return;
        if (v->kind != Value::Kind::Number || v->number < low || v->number > high)
            expected(*v, join(at, name), "a number from " + number_text(low) + " to " + number_text(high));
    }
    // An array of exactly `size` numbers (any size when 0) within [low, high].
    void numbers(const Value& object, const std::string& at, std::string_view name, size_t size,
                 double low = -HUGE_VAL, double high = HUGE_VAL) {
        const Value* list = object.member(name);
        if (!list) return;
        const std::string here = join(at, name);
        const std::string what =
            size ? "an array of " + std::to_string(size) + " numbers" : "an array of numbers";
        if (list->kind != Value::Kind::Array || (size && list->items.size() != size))
            return expected(*list, here, what);
        for (size_t i = 0; i < list->items.size() && ok(); ++i) {
            const Value& x = list->items[i];
            const std::string item = here + "[" + std::to_string(i) + "]";
            if (x.kind != Value::Kind::Number) return expected(x, item, "a number");
            if (x.number < low || x.number > high)
                return expected(x, item, "a number from " + number_text(low) + " to " + number_text(high));
        }
    }
    void boolean(const Value& object, const std::string& at, std::string_view name) {
        if (const Value* v = object.member(name); v && v->kind != Value::Kind::Bool)
            expected(*v, join(at, name), "true or false");
    }
    void one_of(const Value& object, const std::string& at, std::string_view name,
                std::initializer_list<int> values, bool required) {
        const Value* v = object.member(name);
        if (!v) {
            if (required) fail(object, join(at, name) + " is missing");
            return;
        }
        std::string list;
        for (int x : values) {
            if (v->kind == Value::Kind::Number && v->number == double(x)) return;
            list += (list.empty() ? "" : ", ") + std::to_string(x);
        }
        expected(*v, join(at, name), "one of " + list);
    }
    void one_of(const Value& object, const std::string& at, std::string_view name,
                std::initializer_list<std::string_view> values, bool required) {
        const Value* v = object.member(name);
        if (!v) {
            if (required) fail(object, join(at, name) + " is missing");
            return;
        }
        std::string list;
        for (std::string_view x : values) {
            if (v->kind == Value::Kind::String && v->text == x) return;
            list += (list.empty() ? "\"" : ", \"") + std::string(x) + "\"";
        }
        expected(*v, join(at, name), "one of " + list);
    }

    void accessor(const Value& a, const std::string& at) {
        optional_index(a, at, "bufferView");
        whole(a, at, "byteOffset", 0, kMaxWhole);
        one_of(a, at, "componentType", {5120, 5121, 5122, 5123, 5125, 5126}, true);
        boolean(a, at, "normalized");
        whole(a, at, "count", 1, kMaxWhole, true);
        one_of(a, at, "type", {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"}, true);
        numbers(a, at, "max", 0);
        numbers(a, at, "min", 0);
        if (const Value* sparse = object_member(a, at, "sparse", false)) {
            const std::string s = at + ".sparse";
            whole(*sparse, s, "count", 1, kMaxWhole, true);
            if (const Value* indices = object_member(*sparse, s, "indices", true)) {
                required_index(*indices, s + ".indices", "bufferView");
                whole(*indices, s + ".indices", "byteOffset", 0, kMaxWhole);
                one_of(*indices, s + ".indices", "componentType", {5121, 5123, 5125}, true);
            }
            if (const Value* values = object_member(*sparse, s, "values", true)) {
                required_index(*values, s + ".values", "bufferView");
                whole(*values, s + ".values", "byteOffset", 0, kMaxWhole);
            }
        }
    }
    void buffer_view(const Value& v, const std::string& at) {
        required_index(v, at, "buffer");
        whole(v, at, "byteOffset", 0, kMaxWhole);
        whole(v, at, "byteLength", 1, kMaxWhole, true);
        whole(v, at, "byteStride", 4, 252);
        one_of(v, at, "target", {34962, 34963}, false);
    }
    void mesh(const Value& m, const std::string& at) {
        const Value* primitives = m.member("primitives");
        if (!primitives) return fail(m, at + ".primitives is missing");
        if (primitives->kind != Value::Kind::Array || primitives->items.empty())
            return expected(*primitives, at + ".primitives", "an array of at least one primitive");
        each(m, at, "primitives", [&](const Value& p, const std::string& here) {
            if (const Value* attributes = object_member(p, here, "attributes", true))
                for (size_t i = 0; i < attributes->keys.size(); ++i)
                    whole_value(attributes->items[i], here + ".attributes." + attributes->keys[i], 0,
                                kMaxIndex);
            optional_index(p, here, "indices");
            optional_index(p, here, "material");
            one_of(p, here, "mode", {0, 1, 2, 3, 4, 5, 6}, false);
        });
        numbers(m, at, "weights", 0);
    }
    void node(const Value& n, const std::string& at) {
        optional_index(n, at, "mesh");
        optional_index(n, at, "camera");
        optional_index(n, at, "skin");
        index_array(n, at, "children");
        numbers(n, at, "matrix", 16);
        numbers(n, at, "translation", 3);
        numbers(n, at, "rotation", 4, -1.0, 1.0);
        numbers(n, at, "scale", 3);
        numbers(n, at, "weights", 0);
    }
    void texture_info(const Value& m, const std::string& at, std::string_view name) {
        if (const Value* info = object_member(m, at, name, false)) {
            required_index(*info, join(at, name), "index");
            whole(*info, join(at, name), "texCoord", 0, kMaxIndex);
        }
    }
    void material(const Value& m, const std::string& at) {
        if (const Value* pbr = object_member(m, at, "pbrMetallicRoughness", false)) {
            const std::string p = at + ".pbrMetallicRoughness";
            numbers(*pbr, p, "baseColorFactor", 4, 0.0, 1.0);
            number(*pbr, p, "metallicFactor", 0.0, 1.0);
            number(*pbr, p, "roughnessFactor", 0.0, 1.0);
            texture_info(*pbr, p, "baseColorTexture");
            texture_info(*pbr, p, "metallicRoughnessTexture");
        }
        texture_info(m, at, "normalTexture");
        texture_info(m, at, "occlusionTexture");
        texture_info(m, at, "emissiveTexture");
        numbers(m, at, "emissiveFactor", 3, 0.0, 1.0);
        one_of(m, at, "alphaMode", {"OPAQUE", "MASK", "BLEND"}, false);
        number(m, at, "alphaCutoff", 0.0, HUGE_VAL);
        boolean(m, at, "doubleSided");
        if (const Value* extensions = object_member(m, at, "extensions", false)) {
            const std::string e = at + ".extensions";
            if (const Value* specular = object_member(*extensions, e, "KHR_materials_specular", false)) {
                number(*specular, e + ".KHR_materials_specular", "specularFactor", 0.0, 1.0);
            }
        }
    }

    std::optional<JsonProblem> problem_;
};

} // namespace

std::optional<JsonProblem> check_gltf_json(std::string_view text, uint32_t max_depth) {
    Value root;
    Reader reader(text, max_depth);
    if (!reader.read(root)) return reader.problem();
    return Rules().check(root);
}

} // namespace shroud::scene
