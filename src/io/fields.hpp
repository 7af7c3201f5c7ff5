#pragma once
// Field tables: one row per key of a scenario section, {key, member, type, range, unit, doc}.
// A table drives everything the loader and the writer do with a scalar key: reading with its
// type and range check, the unknown-key error with its did-you-mean (the table is the list of
// valid keys), the resolved writer, and the key list docs/scenarios.md is tested against
// (scenario_keys.hpp). The tables themselves are in scenario_fields.hpp; only cross-field checks
// stay hand-written, next to the reader that knows where to report them.
//
// Private (src/io/, never installed): a Field reads through io::Value, which wraps yaml-cpp, a
// private dependency; the public view of the tables is cohort/io/scenario_keys.hpp.
//
// A row reaches its value only through its function pointers, instantiated from a pointer to
// member (`field<&ControllerSpec::k_f>(...)`), so a table is a constexpr array. Nothing in the
// machinery needs the member pointer itself: a table built at run time (a std::vector<Field<P>>)
// whose functions reach a slot of a parameter block instead of a member (`slot_number`) reads,
// range-checks, rejects unknown keys and writes the same way. That is how a section may carry a
// nested free map validated by a table a component supplies at run time (a control law's
// `params:`).
//
// The default of a key is the default member initializer of its spec struct (spec.hpp): the
// table writes it from a value-initialised struct instead of repeating it.

#include <cstdint>
#include <optional>
#include <ranges>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cohort/spec.hpp"
#include "io/yaml_reader.hpp"
#include "io/yaml_writer.hpp"

namespace cohort::io {

// What a key holds; decides its reading, its writing and the "valid" column of its docs row.
enum class FieldType : std::uint8_t {
  kNumber,   // double within `range`
  kInteger,  // int within `range` (both ends whole numbers)
  kUint64,   // a non-negative 64-bit integer (seed)
  kBool,
  kString,
  kVec3,    // [x, y] or [x, y, z], each coordinate within `range`
  kEnum,    // one of the names of enum_names (enum_names.hpp)
  kChoice,  // a bool spelt as one of two words (allocation: auto|fixed)
  kMap,     // a nested section with a table of its own
  kOther,   // lists, ids, regions: read and written by a function of its own or by hand
};

// Every variant of a section (all shapes, all motion types): the `when` of a row valid in all.
inline constexpr std::uint32_t kAnyVariant = ~std::uint32_t{0};

// The `when` bit of variant `v` of a section (an obstacle shape, a motion type, a fault mode).
template <class E>
constexpr std::uint32_t variant_bit(E v) {
  return std::uint32_t{1} << static_cast<unsigned>(v);
}
template <class E, class... More>
constexpr std::uint32_t variant_bits(E v, More... more) {
  return (variant_bit(v) | ... | variant_bit(more));
}

template <class S>
struct Field {
  using Struct = S;

  std::string_view key;
  FieldType type = FieldType::kOther;
  Range range{};          // kNumber, kInteger, kVec3
  std::string_view unit;  // SI, as in docs/scenarios.md; "" = none
  std::string_view doc;   // what it means, one line (docs/scenarios.md has the full text)
  // Reads the value written for `key` into the struct, checking type and range; nullptr = read
  // by hand (a required key, one that needs other sections, one whose node is kept for checks).
  void (*read)(const Value& value, S& out, const Field& field) = nullptr;
  // The value's YAML text for `key: text`; "" leaves the key out (an absent optional).
  std::string (*write)(const S& in, const Field& field) = nullptr;
  // Writes `key:` and a nested block (a section, a block list), instead of `write`.
  void (*write_block)(Writer& w, const S& in, const Field& field) = nullptr;
  std::string (*choices)() = nullptr;  // kEnum, kChoice: "a|b|c"
  std::string_view what;               // kMap: names the map in messages ("a controller map")
  std::uint32_t when = kAnyVariant;    // the variants of the section the key applies to
  bool required = false;               // the loader demands it (by hand, with its own message)
  bool omit_default = false;           // written only when it differs from the default
  std::size_t slot = 0;                // rows built at run time: the slot of a ParamBlock

  // A row with its key and its documentation; the constructors below add how it is read.
  static constexpr Field make(std::string_view key, FieldType type, Range range,
                              std::string_view unit, std::string_view doc) {
    Field f;
    f.key = key;
    f.type = type;
    f.range = range;
    f.unit = unit;
    f.doc = doc;
    return f;
  }

  constexpr bool applies(std::uint32_t variant) const { return (when & variant) != 0; }
  // Modifiers, so a row reads as one line: field<...>(...).only(bits).by_hand().
  constexpr Field only(std::uint32_t bits) const {
    Field f = *this;
    f.when = bits;
    return f;
  }
  constexpr Field by_hand() const {
    Field f = *this;
    f.read = nullptr;
    return f;
  }
  constexpr Field needed() const {
    Field f = *this;
    f.required = true;
    f.read = nullptr;  // a required key is read by hand, with the message that says what to give
    return f;
  }
  constexpr Field when_set() const {
    Field f = *this;
    f.omit_default = true;
    return f;
  }
};

template <class>
struct MemberPointer;
template <class S, class T>
struct MemberPointer<T S::*> {
  using Struct = S;
  using Type = T;
};
template <auto M>
using StructOf = typename MemberPointer<decltype(M)>::Struct;
template <auto M>
using TypeOf = typename MemberPointer<decltype(M)>::Type;

template <class T>
constexpr FieldType field_type() {
  if constexpr (std::is_same_v<T, double>) return FieldType::kNumber;
  if constexpr (std::is_same_v<T, int>) return FieldType::kInteger;
  if constexpr (std::is_same_v<T, std::uint64_t>) return FieldType::kUint64;
  if constexpr (std::is_same_v<T, bool>) return FieldType::kBool;
  if constexpr (std::is_same_v<T, std::string>) return FieldType::kString;
  if constexpr (std::is_same_v<T, Vec3> || std::is_same_v<T, std::optional<Vec3>>) {
    return FieldType::kVec3;
  }
  if constexpr (std::is_enum_v<T>) return FieldType::kEnum;
  return FieldType::kOther;
}

// The value of one type from its node, within the row's range.
template <class T, class S>
T read_value(const Value& value, const Field<S>& f) {
  if constexpr (std::is_same_v<T, double>) {
    return read_number(value, f.range);
  } else if constexpr (std::is_same_v<T, int>) {
    return read_int(value, static_cast<int>(*f.range.lo), static_cast<int>(*f.range.hi));
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return read_uint64(value);
  } else if constexpr (std::is_same_v<T, bool>) {
    return read_bool(value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return read_string(value);
  } else if constexpr (std::is_same_v<T, Vec3> || std::is_same_v<T, std::optional<Vec3>>) {
    return read_vec3(value, f.range);
  } else {
    static_assert(std::is_enum_v<T>, "no reader for this member type");
    return read_enum<T>(value);
  }
}

template <class T>
std::string write_value(const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return format_number(x);
  } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) {
    return std::to_string(x);
  } else if constexpr (std::is_same_v<T, bool>) {
    return x ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return quote(x);
  } else if constexpr (std::is_same_v<T, Vec3>) {
    return format_vec3(x);
  } else if constexpr (std::is_same_v<T, std::optional<Vec3>>) {
    return x ? format_vec3(*x) : "";
  } else {
    static_assert(std::is_enum_v<T>, "no writer for this member type");
    return to_string(x);
  }
}

template <auto M>
void read_member(const Value& value, StructOf<M>& out, const Field<StructOf<M>>& f) {
  out.*M = read_value<TypeOf<M>>(value, f);
}
template <auto M>
std::string write_member(const StructOf<M>& in, const Field<StructOf<M>>& /*f*/) {
  return write_value(in.*M);
}

// A row for a member: number, integer and vector rows take a range, the others none.
template <auto M>
constexpr Field<StructOf<M>> field(std::string_view key, Range range, std::string_view unit,
                                   std::string_view doc) {
  using T = TypeOf<M>;
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, int> || std::is_same_v<T, Vec3> ||
                    std::is_same_v<T, std::optional<Vec3>>,
                "only numbers and vectors have a range");
  Field<StructOf<M>> f = Field<StructOf<M>>::make(key, field_type<T>(), range, unit, doc);
  f.read = &read_member<M>;
  f.write = &write_member<M>;
  return f;
}
template <auto M>
constexpr Field<StructOf<M>> field(std::string_view key, std::string_view doc) {
  using T = TypeOf<M>;
  static_assert(!std::is_same_v<T, double> && !std::is_same_v<T, int> && !std::is_same_v<T, Vec3> &&
                    !std::is_same_v<T, std::optional<Vec3>>,
                "numbers and vectors need a range");
  Field<StructOf<M>> f = Field<StructOf<M>>::make(key, field_type<T>(), {}, "", doc);
  f.read = &read_member<M>;
  f.write = &write_member<M>;
  if constexpr (std::is_enum_v<T>) f.choices = &enum_choices<T>;
  return f;
}

// The range of an integer key, [lo, hi].
constexpr Range integers(int lo, int hi) { return Range{lo, false, hi, false}; }

// A bool member spelt as one of two words: Names[0] is true (allocation: auto -> automatic).
template <auto M, const auto& Names>
void read_choice_member(const Value& value, StructOf<M>& out, const Field<StructOf<M>>& /*f*/) {
  out.*M = read_choice(value, Names) == 0;
}
template <auto M, const auto& Names>
std::string write_choice_member(const StructOf<M>& in, const Field<StructOf<M>>& /*f*/) {
  return std::string(Names[in.*M ? 0 : 1]);
}
template <const auto& Names>
std::string join_choices() {
  return join(Names, "|");
}
template <auto M, const auto& Names>
constexpr Field<StructOf<M>> choice(std::string_view key, std::string_view doc) {
  static_assert(std::is_same_v<TypeOf<M>, bool> && std::size(Names) == 2);
  Field<StructOf<M>> f = Field<StructOf<M>>::make(key, FieldType::kChoice, {}, "", doc);
  f.read = &read_choice_member<M, Names>;
  f.write = &write_choice_member<M, Names>;
  f.choices = &join_choices<Names>;
  return f;
}

// A row whose reading and writing are functions of their own (or the hand-written code around).
template <class S>
constexpr Field<S> other(std::string_view key, std::string_view unit, std::string_view doc,
                         void (*read)(const Value&, S&, const Field<S>&) = nullptr,
                         std::string (*write)(const S&, const Field<S>&) = nullptr,
                         void (*write_block)(Writer&, const S&, const Field<S>&) = nullptr) {
  Field<S> f = Field<S>::make(key, FieldType::kOther, {}, unit, doc);
  f.read = read;
  f.write = write;
  f.write_block = write_block;
  return f;
}

// ---- Operations on a table (any range of Field<S>: a constexpr array, a vector). ----

template <class Table>
using TableStruct = typename std::ranges::range_value_t<Table>::Struct;

// The keys of one or more tables, in order: the valid keys of a map.
template <class... Tables>
std::vector<std::string_view> keys_of(const Tables&... tables) {
  std::vector<std::string_view> keys;
  (
      [&] {
        for (const auto& f : tables) keys.push_back(f.key);
      }(),
      ...);
  return keys;
}

// Fails on the first key of `map` that is in none of `tables` (with the nearest one suggested).
template <class... Tables>
void check_fields(const MapReader& map, const Tables&... tables) {
  const std::vector<std::string_view> keys = keys_of(tables...);
  map.check_keys(keys);
}

// Fails on the first key that exists but does not apply to variant `bit`; `why` completes
// "key 'x' does not apply ..." ("to shape box").
template <class Table>
void check_variant(const MapReader& map, const Table& table, std::uint32_t bit,
                   std::string_view why) {
  std::vector<std::string_view> known;
  for (const auto& f : table) {
    if (f.applies(bit)) known.push_back(f.key);
  }
  const std::vector<std::string_view> all = keys_of(table);
  map.check_keys(known, all, why);
}

// Reads every row of `table` that applies to `variant`, has a reader and is present in `map`, in
// table order; absent keys keep what `out` holds (its default, or a kind's value).
template <class Table>
void read_fields(const MapReader& map, const Table& table, TableStruct<Table>& out,
                 std::uint32_t variant = kAnyVariant) {
  for (const auto& f : table) {
    if (!f.read || !f.applies(variant)) continue;
    if (auto value = map.get(f.key)) f.read(*value, out, f);
  }
}

// Writes every row of `table` that applies to `variant`, in table order. A row without a writer
// of its own is handed to `by_hand(key)`, which must write it and return true.
template <class Table, class ByHand>
void write_fields(Writer& w, const Table& table, const TableStruct<Table>& in,
                  std::uint32_t variant, ByHand&& by_hand) {
  using S = TableStruct<Table>;
  for (const auto& f : table) {
    if (!f.applies(variant)) continue;
    if (f.write_block) {
      f.write_block(w, in, f);
    } else if (f.write) {
      const std::string text = f.write(in, f);
      if (text.empty()) continue;
      if (f.omit_default && text == f.write(S{}, f)) continue;
      w.line(f.key, text);
    } else if (!by_hand(f.key)) {
      throw std::logic_error("resolved writer: nothing writes key '" + std::string(f.key) + "'");
    }
  }
}
template <class Table>
void write_fields(Writer& w, const Table& table, const TableStruct<Table>& in,
                  std::uint32_t variant = kAnyVariant) {
  write_fields(w, table, in, variant, [](std::string_view) { return false; });
}

// `{key: text, ...}` on one line: a small map inside a flow list (outages, regions).
template <class Table>
std::string flow_map(const Table& table, const TableStruct<Table>& in) {
  std::string out = "{";
  for (const auto& f : table) {
    out += (out.size() > 1 ? ", " : "") + std::string(f.key) + ": " + f.write(in, f);
  }
  return out + "}";
}

// ---- Nested sections: a member that is a map with a table of its own. ----

// After reading: the section's cross-field check, at the keys it blames.
template <class T>
using CrossCheck = void (*)(const MapReader& map, const T& value);

template <auto M, const auto& Table, auto Check>
void read_section_member(const Value& value, StructOf<M>& out, const Field<StructOf<M>>& f) {
  const MapReader map(value, f.what);
  check_fields(map, Table);
  read_fields(map, Table, out.*M);
  // By type, not by value: GCC with the sanitizers does not take `&f != nullptr` of a function
  // defined elsewhere as a constant expression.
  if constexpr (!std::is_same_v<decltype(Check), std::nullptr_t>) Check(map, out.*M);
}
template <auto M, const auto& Table>
void write_section_member(Writer& w, const StructOf<M>& in, const Field<StructOf<M>>& f) {
  w.open(f.key);
  write_fields(w, Table, in.*M);
  w.close();
}

// `key: {...}` read into member M with `Table`; `what` names the map in messages; `Check` is its
// cross-field check (nullptr: none).
template <auto M, const auto& Table, auto Check = nullptr>
constexpr Field<StructOf<M>> section(std::string_view key, std::string_view what,
                                     std::string_view doc) {
  Field<StructOf<M>> f = Field<StructOf<M>>::make(key, FieldType::kMap, {}, "", doc);
  f.read = &read_section_member<M, Table, Check>;
  f.write_block = &write_section_member<M, Table>;
  f.what = what;
  return f;
}

// ---- Rows built at run time: a block of numbers addressed by slot. ----

// The values of a map whose keys a component defines at run time (a control law's `params:`):
// its table is a std::vector<Field<ParamBlock>> of slot_number rows, read, range-checked,
// checked for unknown keys and written by the same operations as a constexpr table.
struct ParamBlock {
  std::vector<double> values;
};

inline void read_slot(const Value& value, ParamBlock& out, const Field<ParamBlock>& f) {
  out.values.at(f.slot) = read_number(value, f.range);
}
inline std::string write_slot(const ParamBlock& in, const Field<ParamBlock>& f) {
  return f.slot < in.values.size() ? format_number(in.values[f.slot]) : "";
}
inline Field<ParamBlock> slot_number(std::string_view key, std::size_t slot, Range range,
                                     std::string_view unit, std::string_view doc) {
  Field<ParamBlock> f = Field<ParamBlock>::make(key, FieldType::kNumber, range, unit, doc);
  f.read = &read_slot;
  f.write = &write_slot;
  f.slot = slot;
  return f;
}

}  // namespace cohort::io
