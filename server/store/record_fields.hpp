#pragma once
// A row's plain columns declared once, as a list of fields: the store's
// INSERT and row reader, and a record's JSON (cli), all come from the list.
// A row's parts that are not plain columns (an enum state, a pair of
// columns that are both set or both NULL, times) are written beside it.
// The lists: campaign_fields.hpp, run_fields.hpp.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>

#include "server/store/sqlite_statement.hpp"

namespace strider::store {

template <class Record>
struct RecordField {
  const char* column;    // in the row's table
  const char* json_key;  // in the record's JSON; nullptr: the row has no JSON record
  std::variant<std::string Record::*, std::optional<std::string> Record::*, int Record::*,
               std::uint64_t Record::*, double Record::*, std::optional<std::int64_t> Record::*>
      member;
  // A number's valid range when read back from JSON (integers and reals alike).
  double lo = 0, hi = 0;
  // A JSON record that lacks the key keeps the Record's default: fields added
  // after the first records were written. Optional values may always be
  // absent (null).
  bool required = true;
};

// "a, b, c, " : the columns in the list's order, each followed by ", "
// (each prefixed "PREFIX." when a query names the table).
template <class Fields>
std::string column_list(const Fields& fields, const std::string& prefix = "") {
  std::string s;
  for (const auto& f : fields) s += (prefix.empty() ? "" : prefix + ".") + std::string(f.column) + ", ";
  return s;
}

// "INSERT INTO table (the fields' columns, then extra) VALUES (?, ...)": the
// fields bind from parameter 1 (bind_fields), the extra columns after them.
template <class Fields>
std::string insert_statement(const char* table, const Fields& fields, std::initializer_list<const char*> extra) {
  std::string columns = column_list(fields), marks;
  for (std::size_t k = 0; k < fields.size(); ++k) marks += "?, ";
  for (const char* c : extra) {
    columns += std::string(c) + ", ";
    marks += "?, ";
  }
  columns.resize(columns.size() - 2);
  marks.resize(marks.size() - 2);
  return "INSERT INTO " + std::string(table) + " (" + columns + ") VALUES (" + marks + ")";
}

// Binds the fields' values to parameters first, first + 1, ...; returns the
// next free parameter.
template <class Record, class Fields>
int bind_fields(SqliteStatement& st, int first, const Record& record, const Fields& fields) {
  int i = first;
  for (const auto& f : fields) {
    std::visit(
        [&](auto member) {
          const auto& v = record.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::optional<std::string>>) {
            if (v) st.bind(i, *v); else st.bind_null(i);
          } else if constexpr (std::is_same_v<T, std::uint64_t>) {
            st.bind(i, static_cast<std::int64_t>(v));  // seeds below 2^63 (kMaxSeed)
          } else {
            st.bind(i, v);
          }
        },
        f.member);
    ++i;
  }
  return i;
}

// Reads the fields from columns first, first + 1, ... of the current row;
// returns the next column.
template <class Record, class Fields>
int read_fields(const SqliteStatement& r, int first, Record& record, const Fields& fields) {
  int col = first;
  for (const auto& f : fields) {
    std::visit(
        [&](auto member) {
          auto& v = record.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::optional<std::string>>) {
            if (r.is_null(col)) v.reset(); else v = r.column_text(col);
          } else if constexpr (std::is_same_v<T, std::optional<std::int64_t>>) {
            if (r.is_null(col)) v.reset(); else v = r.column_int64(col);
          } else if constexpr (std::is_same_v<T, std::string>) {
            v = r.column_text(col);
          } else if constexpr (std::is_same_v<T, double>) {
            v = r.column_double(col);
          } else {
            v = static_cast<T>(r.column_int64(col));
          }
        },
        f.member);
    ++col;
  }
  return col;
}

inline constexpr double kMaxSeed = 9.2e18;  // below 2^63: SQLite's and the records' integers are signed

}  // namespace strider::store
