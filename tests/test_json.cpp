// JSON output: the writer, and `solve` / `coeffs --format json` against their CSV.
#include "support.hpp"

#include <cornering/io/json.hpp>

#include <cstdint>
#include <cstring>
#include <limits>
#include <map>

namespace {

/// A parsed JSON value. Numbers keep their text, to compare with the CSV's.
struct Json {
  enum class Type { null, boolean, number, string, array, object };
  Type type = Type::null;
  bool boolean = false;
  double number = 0.0;
  std::string text;  // a string's value, or a number as written
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;  // in document order

  const Json& at(const std::string& key) const {
    for (const auto& [k, v] : members) {
      if (k == key) return v;
    }
    throw std::runtime_error("no member \"" + key + "\"");
  }
  bool has(const std::string& key) const {
    for (const auto& m : members) {
      if (m.first == key) return true;
    }
    return false;
  }
};

/// A strict RFC 8259 parser (no NaN, no trailing commas, one value, nothing after it).
class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}

  Json parse() {
    Json v = value();
    space();
    if (at_ != s_.size()) fail("text after the value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON: " + what + " at offset " + std::to_string(at_));
  }
  void space() {
    while (at_ < s_.size() && std::strchr(" \t\n\r", s_[at_])) ++at_;
  }
  char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++at_;
  }
  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (s_.compare(at_, n, word) != 0) return false;
    at_ += n;
    return true;
  }

  Json value() {
    space();
    Json v;
    const char c = peek();
    if (c == '{') {
      v.type = Json::Type::object;
      ++at_;
      space();
      if (peek() == '}') {
        ++at_;
        return v;
      }
      for (;;) {
        space();
        std::string key = string();
        space();
        expect(':');
        v.members.emplace_back(std::move(key), value());
        space();
        if (peek() == ',') {
          ++at_;
          continue;
        }
        expect('}');
        return v;
      }
    }
    if (c == '[') {
      v.type = Json::Type::array;
      ++at_;
      space();
      if (peek() == ']') {
        ++at_;
        return v;
      }
      for (;;) {
        v.items.push_back(value());
        space();
        if (peek() == ',') {
          ++at_;
          continue;
        }
        expect(']');
        return v;
      }
    }
    if (c == '"') {
      v.type = Json::Type::string;
      v.text = string();
      return v;
    }
    if (literal("true")) {
      v.type = Json::Type::boolean;
      v.boolean = true;
      return v;
    }
    if (literal("false")) {
      v.type = Json::Type::boolean;
      return v;
    }
    if (literal("null")) return v;
    return number();
  }

  std::string string() {
    expect('"');
    std::string out;
    for (;;) {
      if (at_ >= s_.size()) fail("unterminated string");
      const char c = s_[at_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("a raw control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      const char e = peek();
      ++at_;
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (at_ + 4 > s_.size()) fail("a short \\u escape");
          const unsigned code = static_cast<unsigned>(std::stoul(s_.substr(at_, 4), nullptr, 16));
          at_ += 4;
          if (code >= 0x80) fail("this test parser reads only ASCII \\u escapes");
          out += static_cast<char>(code);
          break;
        }
        default: fail("a bad escape");
      }
    }
  }

  Json number() {
    // -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    const std::size_t start = at_;
    auto digits = [&] {
      const std::size_t from = at_;
      while (std::isdigit(static_cast<unsigned char>(peek()))) ++at_;
      if (at_ == from) fail("expected a digit");
    };
    if (peek() == '-') ++at_;
    if (peek() == '0') {
      ++at_;
    } else {
      digits();
    }
    if (peek() == '.') {
      ++at_;
      digits();
    }
    if (peek() == 'e' || peek() == 'E') {
      ++at_;
      if (peek() == '+' || peek() == '-') ++at_;
      digits();
    }
    Json v;
    v.type = Json::Type::number;
    v.text = s_.substr(start, at_ - start);
    v.number = std::strtod(v.text.c_str(), nullptr);
    if (!std::isfinite(v.number)) fail("a number out of range");
    return v;
  }

  const std::string& s_;
  std::size_t at_ = 0;
};

Json parse_json(const std::string& text) { return JsonParser(text).parse(); }

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// Every CSV row of `csv` equals the JSON row: same names, same number text.
void check_rows_match(const test::Csv& csv, const Json& rows) {
  REQUIRE(rows.type == Json::Type::array);
  REQUIRE(rows.items.size() == csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const Json& row = rows.items[i];
    REQUIRE(row.type == Json::Type::object);
    REQUIRE(row.members.size() == csv.header.size());
    for (std::size_t c = 0; c < csv.header.size(); ++c) {
      const std::string& name = csv.header[c];
      const std::string& field = csv.rows[i].at(c);
      INFO("row " << i << ", column " << name << ": CSV " << field);
      CHECK(row.members[c].first == name);  // the same order too
      const Json& v = row.at(name);
      if (name == "manoeuvre" || name == "clutch" || name == "tyre_limit" || name == "regime") {  // the text columns
        REQUIRE(v.type == Json::Type::string);
        CHECK(v.text == field);
      } else if (name == "stable" && field.empty()) {  // a quasi-steady state: not judged
        CHECK(v.type == Json::Type::null);
      } else if (name == "stable") {
        REQUIRE(v.type == Json::Type::boolean);
        CHECK(v.boolean == (field == "1"));
      } else if (field.empty()) {  // an optional number the row does not have (wn, zeta of a real pair)
        CHECK(v.type == Json::Type::null);
      } else {
        REQUIRE(v.type == Json::Type::number);
        CHECK(v.text == field);  // both the shortest round-trip text: bit for bit the same double
        CHECK(bits(v.number) == bits(std::stod(field)));
      }
    }
  }
}

}  // namespace

TEST_CASE("json: the writer separates, nests and escapes", "[json]") {
  cornering::JsonWriter w;
  w.begin_object();
  w.key("a").begin_array().number(1).number(2.5).number(-0.001).begin_object().end_object().begin_array().end_array();
  w.end_array();
  w.key("s").string("q\"b\\\n\t\x01 é");
  w.key("t").boolean(true).key("f").boolean(false).key("n").null();
  w.key("k\"ey").number(0);
  w.end_object();
  CHECK(w.complete());
  CHECK(w.text() ==
        "{\"a\":[1,2.5,-0.001,{},[]],\"s\":\"q\\\"b\\\\\\n\\t\\u0001 é\",\"t\":true,\"f\":false,\"n\":null,"
        "\"k\\\"ey\":0}\n");
  const Json v = parse_json(w.text());
  CHECK(v.at("s").text == "q\"b\\\n\t\x01 é");
  CHECK(v.at("a").items.size() == 5);
  CHECK(v.has("k\"ey"));
}

TEST_CASE("json: pretty layout puts the outer elements on their own lines", "[json]") {
  cornering::JsonWriter w(2);
  w.begin_object().key("rows").begin_array();
  w.begin_object().key("x").number(1).key("y").number(2).end_object();
  w.begin_object().key("x").number(3).key("y").number(4).end_object();
  w.end_array().key("failures").begin_array().end_array().end_object();
  CHECK(w.text() ==
        "{\n"
        "  \"rows\": [\n"
        "    {\"x\":1,\"y\":2},\n"
        "    {\"x\":3,\"y\":4}\n"
        "  ],\n"
        "  \"failures\": []\n"
        "}\n");
  CHECK(parse_json(w.text()).at("rows").items.at(1).at("y").number == 4.0);
}

TEST_CASE("json: numbers are the shortest text that reads back exactly", "[json]") {
  std::vector<double> values = {0.0,     -0.0,     1.0,     0.1,    1.0 / 3.0, 20.0,    -520.633711261445,
                                1e-300,  5e-324,   1e300,   2.2250738585072014e-308,
                                std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
  std::uint64_t state = 0x9e3779b97f4a7c15ull;  // a fixed sequence of random bit patterns
  while (values.size() < 2000) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    double x;
    std::memcpy(&x, &state, sizeof x);
    if (std::isfinite(x)) values.push_back(x);
  }
  for (double x : values) {
    cornering::JsonWriter w;
    w.begin_array().number(x).end_array();
    const Json v = parse_json(w.text());
    INFO(w.text());
    REQUIRE(v.items.size() == 1);
    CHECK(bits(v.items[0].number) == bits(x));
    CHECK(v.items[0].text == cornering::format_double(x));  // the CSV's text
  }
  CHECK(cornering::JsonWriter().number(0.1).text() == "0.1\n");
  CHECK(cornering::JsonWriter().number(20).text() == "20\n");
  CHECK(cornering::JsonWriter().number(1e-5).text() == "1e-05\n");
}

TEST_CASE("json: NaN and infinity are refused, never written", "[json]") {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    cornering::JsonWriter w;
    w.begin_array().number(1);
    const std::string before = w.text();
    CHECK_THROWS_AS(w.number(bad), cornering::JsonError);
    CHECK(w.text() == before);
  }
  cornering::SteadyState s;
  s.manoeuvre = cornering::Manoeuvre::constant_speed(20.0);
  s.ay = 4.0;
  s.u = 20.0;
  s.Mz2 = std::nan("");
  cornering::JsonWriter w(2);
  w.begin_array();
  CHECK_FALSE(cornering::write_row(w, cornering::steady_state_table(), s));
  CHECK(w.text() == "[");  // nothing of the row
  s.Mz2 = 0.0;
  cornering::RowContext study;
  study.keys = {"body.mass"};
  study.values = {std::numeric_limits<double>::infinity()};
  CHECK_FALSE(cornering::write_row(w, cornering::solve_table(), s, study));
  CHECK(w.text() == "[");
}

TEST_CASE("json: calls out of order are errors of the caller", "[json]") {
  CHECK_THROWS_AS(cornering::JsonWriter().key("x"), cornering::JsonError);
  CHECK_THROWS_AS(cornering::JsonWriter().begin_object().number(1), cornering::JsonError);
  CHECK_THROWS_AS(cornering::JsonWriter().begin_object().string("x"), cornering::JsonError);
  CHECK_THROWS_AS(cornering::JsonWriter().begin_array().key("x"), cornering::JsonError);
  CHECK_THROWS_AS(cornering::JsonWriter().begin_array().end_object(), cornering::JsonError);
  CHECK_THROWS_AS(cornering::JsonWriter().begin_object().key("x").end_object(), cornering::JsonError);
  CHECK_THROWS_AS(cornering::JsonWriter().end_array(), cornering::JsonError);
  CHECK_THROWS_AS(cornering::JsonWriter().number(1).number(2), cornering::JsonError);
  cornering::JsonWriter open;
  open.begin_object();
  CHECK_FALSE(open.complete());
}

TEST_CASE("json: a steady state has the CSV's columns as members", "[json]") {
  const cornering::Model model(cornering::reference_vehicle());
  cornering::SteadyStateSolver solver(model, cornering::Manoeuvre::constant_steer(0.05));
  const cornering::SolveResult r = solver.solve(3.0);
  REQUIRE(r.summary.converged());
  const double l = model.derived().l;
  cornering::JsonWriter one;
  REQUIRE(cornering::write_row(one, cornering::steady_state_table(), r.state));
  const Json v = parse_json(one.text());
  const std::vector<std::string> columns = cornering::steady_state_table().names();
  // manoeuvre, 20 numbers, T, Td, clutch, tyre_limit, stable, eig_max_re, wn, zeta, then the quasi-steady
  // model's ax, Tb, kappa11, kappa12, Fx11, Fx12, regime
  REQUIRE(columns.size() == 36);
  REQUIRE(v.members.size() == columns.size());
  for (std::size_t i = 0; i < columns.size(); ++i) CHECK(v.members[i].first == columns[i]);
  CHECK(v.at("manoeuvre").text == "steer");
  CHECK(v.at("held").number == 0.05);
  CHECK(v.at("ay").number == r.state.ay);
  CHECK(v.at("delta_minus_l_rho").number == r.state.delta - l * r.state.rho);
  CHECK(v.at("Mz2").number == r.state.Mz2);
  CHECK(v.at("Fz22").number == r.state.Fz22);
  CHECK(v.at("stable").boolean == r.state.stable);

  // The same row through the CSV writer: field for field the same text.
  cornering::CsvWriter csv;
  csv.header(cornering::steady_state_table());
  REQUIRE(csv.row(cornering::steady_state_table(), r.state));
  cornering::JsonWriter rows;
  rows.begin_array();
  REQUIRE(cornering::write_row(rows, cornering::steady_state_table(), r.state));
  rows.end_array();
  check_rows_match(test::parse_csv(csv.text()), parse_json(rows.text()));

  // Extra members (the varied keys of a study) come last.
  cornering::JsonWriter w;
  cornering::RowContext study;
  study.keys = {"rear_axle.roll_stiffness"};
  study.values = {30000.0};
  REQUIRE(cornering::write_row(w, cornering::solve_table(), r.state, study));
  const Json with_extra = parse_json(w.text());
  REQUIRE(with_extra.members.size() == columns.size() + 1);
  CHECK(with_extra.members.back().first == "rear_axle.roll_stiffness");
  CHECK(with_extra.members.back().second.number == 30000.0);
}

TEST_CASE("json: solve --format json parses and matches the CSV", "[json]") {
  const std::vector<std::vector<std::string>> requests = {
      {"--speed", "20", "--ay", "2,4,6"},
      {"--steer-deg", "5", "--ay", "1,3"},
      {"--radius", "-35", "--ay", "-2,-5", "--differential", "open"},
      {"--speed", "25", "--ay", "3", "--tyre", "linear", "--vary", "rear_axle.roll_stiffness=20000:30000:3"},
  };
  for (const auto& request : requests) {
    std::vector<std::string> csv_args = {"solve"};
    csv_args.insert(csv_args.end(), request.begin(), request.end());
    std::vector<std::string> json_args = csv_args;
    json_args.insert(json_args.end(), {"--format", "json"});
    const test::CliResult csv = test::run_cli(csv_args);
    const test::CliResult json = test::run_cli(json_args);
    INFO(csv_args.back() << "\n" << json.err << "\n" << json.out);
    REQUIRE(csv.exit_code == 0);
    REQUIRE(json.exit_code == 0);
    const Json doc = parse_json(json.out);
    REQUIRE(doc.type == Json::Type::object);
    REQUIRE(doc.members.size() == 2);
    CHECK(doc.members[0].first == "rows");
    CHECK(doc.members[1].first == "failures");
    CHECK(doc.at("failures").items.empty());
    const test::Csv table = test::parse_csv(csv.out);
    REQUIRE(!table.rows.empty());
    check_rows_match(table, doc.at("rows"));
  }
}

TEST_CASE("json: solve lists its failures and keeps the exit code", "[json]") {
  // One request beyond the limit (the fold at 8.996 m/s^2): exit 4 in both formats.
  const test::CliResult csv = test::run_cli({"solve", "--speed", "20", "--ay", "4,9.5"});
  const test::CliResult json = test::run_cli({"solve", "--speed", "20", "--ay", "4,9.5", "--format", "json"});
  CHECK(csv.exit_code == 4);
  CHECK(json.exit_code == 4);
  CHECK(json.err == csv.err);  // the same message for the person
  const Json doc = parse_json(json.out);
  check_rows_match(test::parse_csv(csv.out), doc.at("rows"));
  REQUIRE(doc.at("rows").items.size() == 1);
  const Json& failures = doc.at("failures");
  REQUIRE(failures.items.size() == 1);
  const Json& f = failures.items[0];
  CHECK(f.at("manoeuvre").text == "speed");
  CHECK(f.at("held").number == 20.0);
  CHECK(f.at("ay").number == 9.5);
  CHECK(f.at("message").text.find("beyond the limit") != std::string::npos);
  CHECK(f.at("message").text.find("8.99579") != std::string::npos);

  // Nothing solved: the CSV writes nothing, the JSON still says why.
  const test::CliResult none_csv = test::run_cli({"solve", "--speed", "20", "--ay", "9.5"});
  const test::CliResult none_json = test::run_cli({"solve", "--speed", "20", "--ay", "9.5", "--format", "json"});
  CHECK(none_csv.exit_code == 4);
  CHECK(none_csv.out.empty());
  CHECK(none_json.exit_code == 4);
  const Json none = parse_json(none_json.out);
  CHECK(none.at("rows").items.empty());
  CHECK(none.at("failures").items.size() == 1);

  // A study: the failure names its variant.
  const test::CliResult study = test::run_cli({"solve", "--speed", "20", "--ay", "9.5", "--format", "json", "--vary",
                                               "rear_axle.roll_stiffness=20000:30000:2"});
  CHECK(study.exit_code == 4);
  const Json s = parse_json(study.out);
  REQUIRE(s.at("failures").items.size() == 2);
  CHECK(s.at("failures").items[0].at("rear_axle.roll_stiffness").number == 20000.0);
  CHECK(s.at("failures").items[1].at("rear_axle.roll_stiffness").number == 30000.0);

  CHECK(test::run_cli({"solve", "--speed", "20", "--ay", "4", "--format", "xml"}).exit_code == 2);
}

TEST_CASE("json: solve --format json -o FILE writes the file, not stdout", "[json]") {
  test::TempDir dir;
  const std::string file = dir.file("states.json");
  const test::CliResult r = test::run_cli({"solve", "--speed", "20", "--ay", "2", "--format", "json", "-o", file});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.empty());
  CHECK(parse_json(test::read_file(file)).at("rows").items.size() == 1);
}

TEST_CASE("json: coeffs --format json and csv give the library's exact values", "[json]") {
  const cornering::DerivedQuantities q = cornering::derive(cornering::reference_vehicle());
  const std::vector<std::pair<std::string, double>> expected = {
      {"K0", q.K0}, {"G", q.G}, {"F", q.F},   {"C1", q.C1}, {"C2", q.C2}, {"k1", q.k1},
      {"k2", q.k2}, {"B1", q.B1}, {"B2", q.B2}, {"A", q.A},   {"Cc", q.Cc},
      {"G_eff", q.G}, {"F_eff", q.F}};  // the bundled car's locked differential: G and F act
  const test::CliResult json = test::run_cli({"coeffs", "--format", "json"});
  const test::CliResult csv = test::run_cli({"coeffs", "--format", "csv"});
  const test::CliResult text = test::run_cli({"coeffs"});
  REQUIRE(json.exit_code == 0);
  REQUIRE(csv.exit_code == 0);
  REQUIRE(text.exit_code == 0);
  const Json doc = parse_json(json.out);
  const test::Csv table = test::parse_csv(csv.out);
  REQUIRE(doc.members.size() == expected.size() + 1);  // and the differential, last
  REQUIRE(table.header.size() == expected.size() + 1);
  CHECK(doc.members.back().first == "differential");
  CHECK(doc.members.back().second.text == "locked");
  CHECK(table.header.back() == "differential");
  CHECK(table.rows[0].back() == "locked");
  REQUIRE(table.rows.size() == 1);
  std::istringstream lines(text.out);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& [name, value] = expected[i];
    INFO(name);
    CHECK(doc.members[i].first == name);
    CHECK(bits(doc.members[i].second.number) == bits(value));
    CHECK(table.header[i] == name);
    CHECK(table.rows[0][i] == doc.members[i].second.text);
    // The table for people: the same quantity to its 6 significant digits.
    std::string row_name;
    double shown = 0.0;
    lines >> row_name >> shown;
    lines.ignore(1000, '\n');
    CHECK(row_name == name);
    CHECK(test::close(shown, value, 5e-6));
  }
  // The paper's numbers (section 3): K0 = 0.00333 s^2/m, G = -0.0163 s^2/m, F = 0.519 m.
  CHECK(test::close(doc.at("K0").number, 0.00333, 1e-3));
  CHECK(test::close(doc.at("G").number, -0.0163, 1e-3));
  CHECK(test::close(doc.at("F").number, 0.519, 1e-3));

  // --differential: open takes G and F out of the ay -> 0 laws; a limited-slip
  // differential with a preload is stuck there (G and F act); a viscous
  // coupling alone has no closed form (null, an empty field, "-").
  const test::CliResult open = test::run_cli({"coeffs", "--format", "json", "--differential", "open"});
  REQUIRE(open.exit_code == 0);
  CHECK(parse_json(open.out).at("G_eff").number == 0.0);
  CHECK(parse_json(open.out).at("F_eff").number == 0.0);
  CHECK(parse_json(open.out).at("G").number == q.G);
  const std::string sports = test::data_file("vehicles/sports_rwd_mf61.toml");
  const test::CliResult lsd = test::run_cli({"coeffs", "--format", "json", "--vehicle", sports});
  REQUIRE(lsd.exit_code == 0);
  CHECK(parse_json(lsd.out).at("G_eff").number == parse_json(lsd.out).at("G").number);
  const std::vector<std::string> viscous = {"coeffs", "--vehicle", sports, "--set", "limited_slip.preload=0",
                                            "--set", "limited_slip.torque_bias_ratio=1"};
  std::vector<std::string> viscous_json = viscous;
  viscous_json.insert(viscous_json.end(), {"--format", "json"});
  const test::CliResult v = test::run_cli(viscous_json);
  REQUIRE(v.exit_code == 0);
  CHECK(parse_json(v.out).at("G_eff").type == Json::Type::null);
  const test::CliResult vt = test::run_cli(viscous);
  CHECK(vt.out.find("no closed form") != std::string::npos);
  CHECK(vt.out.find("nan") == std::string::npos);

  // A --set reaches the JSON too.
  const test::CliResult stiffer =
      test::run_cli({"coeffs", "--format", "json", "--set", "rear_axle.roll_stiffness=30000"});
  REQUIRE(stiffer.exit_code == 0);
  CHECK(parse_json(stiffer.out).at("B2").number > q.B2);
}

TEST_CASE("json: sweep --format json holds every curve and point of the CSV, value for value", "[json][cli]") {
  const std::vector<std::string> run = {"sweep", "--speed", "20,30", "--differential", "open", "--vary",
                                        "body.mass=1100:1300:3", "--jobs", "2"};
  std::vector<std::string> as_json = run;
  as_json.insert(as_json.end(), {"--format", "json"});
  const test::CliResult csv = test::run_cli(run);
  const test::CliResult json = test::run_cli(as_json);
  REQUIRE(csv.exit_code == 0);
  REQUIRE(json.exit_code == 0);
  const test::Csv table = test::parse_csv(csv.out);
  const Json doc = parse_json(json.out);
  const Json& curves = doc.at("curves");
  REQUIRE(curves.items.size() == 6);  // 3 variants x 2 speeds, numbered as the CSV
  std::size_t row = 0;
  for (std::size_t c = 0; c < curves.items.size(); ++c) {
    const Json& curve = curves.items[c];
    CAPTURE(c);
    CHECK(curve.at("curve").number == static_cast<double>(c));
    CHECK(curve.at("differential").text == "open");
    CHECK(curve.at("vehicle").text == "compact-rwd");
    CHECK(curve.at("complete").boolean);
    CHECK(curve.at("held").number == (c % 2 == 0 ? 20.0 : 30.0));
    CHECK(curve.at("body.mass").number == 1100.0 + 100.0 * static_cast<double>(c / 2));
    for (const Json& p : curve.at("points").items) {
      REQUIRE(row < table.rows.size());
      CHECK(table.rows[row][table.column("curve")] == std::to_string(c));
      // Every member is the CSV's field: the same shortest round-trip text,
      // null for an empty field, true/false for 1/0.
      for (const auto& [name, value] : p.members) {
        CAPTURE(name);
        const std::string& field = table.rows[row][table.column(name)];
        if (value.type == Json::Type::null) {
          CHECK(field.empty());
        } else if (value.type == Json::Type::boolean) {
          CHECK(field == (value.boolean ? "1" : "0"));
        } else {
          CHECK(value.text == field);
        }
      }
      ++row;
    }
  }
  CHECK(row == table.rows.size());
  // The same bytes for any --jobs.
  std::vector<std::string> serial = as_json;
  serial.back() = "json";
  serial[8] = "1";
  CHECK(test::run_cli(serial).out == json.out);
  // Another format is a usage error.
  const test::CliResult bad = test::run_cli({"sweep", "--speed", "20", "--format", "xml"});
  CHECK(bad.exit_code == 2);
}
