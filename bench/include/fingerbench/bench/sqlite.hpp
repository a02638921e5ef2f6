#pragma once
// A thin RAII layer over libsqlite3: a connection, prepared statements with typed binds and
// columns, and transactions. Errors throw SqliteError naming the database file and statement.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace fingerbench::bench {

class SqliteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Database {
 public:
  enum class Mode { ReadOnly, ReadWrite, Create };
  Database(const std::filesystem::path& path, Mode mode);
  ~Database();
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(std::string_view sql);  // one or more statements, no results
  std::int64_t last_insert_rowid() const;
  const std::filesystem::path& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  [[noreturn]] void raise(std::string_view what) const;

 private:
  void close() noexcept;
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

class Statement {
 public:
  Statement(const Database& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Binds are 1-based, as in SQLite.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind_null(int index);

  bool step();   // true while a row is available
  void run();    // step to completion (INSERT, UPDATE, ...), then reset
  void reset();  // ready to bind and run again
  bool is_null(int column) const;
  std::int64_t int64(int column) const;
  double real(int column) const;
  std::string text(int column) const;  // "" for NULL
  int column_count() const;
  std::string column_name(int column) const;
  sqlite3_stmt* handle() const { return stmt_; }

 private:
  const Database* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

// Binds consecutive parameters from 1: `RowBinder(stmt).add(a).add(b).null().add(c);`.
class RowBinder {
 public:
  explicit RowBinder(Statement& statement) : statement_(statement) {}
  template <class T>
  RowBinder& add(const T& value) {
    statement_.bind(next_++, value);
    return *this;
  }
  RowBinder& null() {
    statement_.bind_null(next_++);
    return *this;
  }

 private:
  Statement& statement_;
  int next_ = 1;
};

// BEGIN IMMEDIATE on construction, ROLLBACK on destruction unless commit() was called.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace fingerbench::bench
