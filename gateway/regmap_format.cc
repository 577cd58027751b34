#include "gateway/regmap_format.h"

#include "config/loader/json.h"

#include <algorithm>
#include <limits>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "gateway/modbus.h"
#include "modbus/registers.h"
#include "modbus/spec.h"

namespace hils::gateway {

using config::Access;
using config::RegisterEntry;
using config::RegisterMap;
using modbus::DataType;
using modbus::Table;

namespace {

constexpr Table kTables[] = {Table::kCoil, Table::kDiscreteInput, Table::kInputRegister,
                             Table::kHoldingRegister};

// Entries in table order, then address order.
std::vector<const RegisterEntry*> Sorted(const RegisterMap& map) {
  std::vector<const RegisterEntry*> v;
  for (Table t : kTables) {
    std::vector<const RegisterEntry*> part;
    for (const auto& e : map.entries) {
      if (e.table == t) part.push_back(&e);
    }
    std::stable_sort(part.begin(), part.end(),
                     [](auto* a, auto* b) { return a->address < b->address; });
    v.insert(v.end(), part.begin(), part.end());
  }
  return v;
}

std::string TypeText(const RegisterEntry& e) {
  return e.memory
             ? fmt::format(
                   "{}[{}]",
                   e.table == Table::kCoil || e.table == Table::kDiscreteInput ? "BOOL" : "WORD",
                   e.count)
             : std::string(modbus::TypeName(e.type));
}

std::string AddressRange(const RegisterEntry& e) {
  return e.Width() == 1 ? fmt::format("{}", e.address)
                        : fmt::format("{}..{}", e.address, e.End() - 1);
}

std::string SiemensText(const RegisterEntry& e) {
  const auto a = config::SiemensDataAddress(e.table, e.address);
  return a ? fmt::format("{}", *a) : "-";
}

std::string OrderText(const RegisterEntry& e) {
  if (e.memory || modbus::TypeWidth(e.type) == 1) return "-";
  return std::string(modbus::WordOrderName(e.word_order));
}

std::string ScaleText(const RegisterEntry& e) {
  if (e.memory || (e.scale == 1.0 && e.offset == 0.0)) return "";
  return e.offset == 0.0 ? fmt::format("x{}", e.scale) : fmt::format("x{} {:+}", e.scale, e.offset);
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string JsonString(const std::string& s) { return config::JsonQuote(s); }

}  // namespace

std::string RangeText(const RegisterEntry& e) {
  if (e.memory) return "";
  const auto full = config::EdgeRange(e);
  if (e.min == full.first && e.max == full.second) {
    if (e.type == DataType::kReal || e.type == DataType::kLreal) return "any";
    return fmt::format("{} .. {}", e.min, e.max);
  }
  return fmt::format("{} .. {}", e.min, e.max);
}

std::string FormatTable(const RegisterMap& map) {
  const std::vector<std::string> head = {"name",  "table",  "addr",       "ref",   "MB_DATA_ADDR",
                                         "type",  "order",  "unit",       "scale", "access",
                                         "range", "signal", "description"};
  std::vector<std::vector<std::string>> rows;
  for (const RegisterEntry* e : Sorted(map)) {
    rows.push_back({e->name, std::string(modbus::TableName(e->table)), AddressRange(*e),
                    config::ModiconAddress(e->table, e->address), SiemensText(*e), TypeText(*e),
                    OrderText(*e), e->unit, ScaleText(*e), e->access == Access::kRW ? "RW" : "R",
                    RangeText(*e), e->memory ? "(memory)" : e->signal, e->description});
  }
  std::vector<size_t> w(head.size());
  for (size_t i = 0; i < head.size(); ++i) w[i] = head[i].size();
  for (const auto& r : rows) {
    for (size_t i = 0; i + 1 < r.size(); ++i) w[i] = std::max(w[i], r[i].size());
  }
  std::string out;
  auto line = [&](const std::vector<std::string>& r) {
    std::string l;
    for (size_t i = 0; i < r.size(); ++i) {
      l += i + 1 < r.size() ? fmt::format("{:<{}}  ", r[i], w[i]) : r[i];
    }
    out += l + "\n";
  };
  line(head);
  for (const auto& r : rows) line(r);
  if (map.unit_id) out += fmt::format("unit id pinned: {}\n", *map.unit_id);
  return out;
}

std::string ExportCsv(const RegisterMap& map) {
  std::string out =
      "name,kind,table,address,count,modicon,mb_data_addr,type,word_order,scale,offset,unit,"
      "access,min,max,signal,description\n";
  for (const RegisterEntry* e : Sorted(map)) {
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", CsvField(e->name),
        e->memory ? "memory" : "value", modbus::TableName(e->table), e->address, e->Width(),
        config::ModiconAddress(e->table, e->address), SiemensText(*e), TypeText(*e), OrderText(*e),
        e->memory ? "" : fmt::format("{}", e->scale), e->memory ? "" : fmt::format("{}", e->offset),
        CsvField(e->unit), e->access == Access::kRW ? "RW" : "R",
        e->memory ? "" : fmt::format("{}", e->min), e->memory ? "" : fmt::format("{}", e->max),
        CsvField(e->signal), CsvField(e->description));
  }
  return out;
}

std::string ExportMarkdown(const RegisterMap& map, const std::string& source) {
  std::string out = fmt::format(
      "# Register map\n\n"
      "<!-- Generated by `hils regmap export --format md` from {0}. Do not edit by hand: "
      "tests/gateway/regmap_docs_test checks it is current. -->\n\n"
      "Source: `{0}`. Addresses are 0-based PDU addresses; *ref* is the 1-based Modicon "
      "reference (0xxxx coils, 1xxxx discrete inputs, 3xxxx input registers, 4xxxx holding "
      "registers); *MB_DATA_ADDR* is what a Siemens S7-1200/1500 `MB_CLIENT` takes with "
      "MB_MODE 0 (read) or 1 (write). 32-bit values are two registers in the given word order "
      "(ABCD = high word first, as Siemens sends a REAL). Values are in the listed unit; the "
      "plant's SI signals are converted once at the map (rad -> deg, N -> kN, fraction -> %, "
      "Pa -> bar). Writes outside *range* are refused with exception 03 and never applied.\n",
      source);
  if (map.unit_id) out += fmt::format("\nUnit id pinned: {}.\n", *map.unit_id);
  for (Table t : kTables) {
    std::vector<const RegisterEntry*> v;
    for (const RegisterEntry* e : Sorted(map)) {
      if (e->table == t) v.push_back(e);
    }
    if (v.empty()) continue;
    out += fmt::format("\n## {}\n\n", modbus::TableName(t));
    out +=
        "| name | addr | ref | MB_DATA_ADDR | type | order | unit | access | range | signal | "
        "description |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const RegisterEntry* e : v) {
      std::string unit = e->unit;
      if (const std::string s = ScaleText(*e); !s.empty()) unit += " (raw " + s + ")";
      out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", e->name,
                         AddressRange(*e), config::ModiconAddress(e->table, e->address),
                         SiemensText(*e), TypeText(*e), OrderText(*e), unit,
                         e->access == Access::kRW ? "RW" : "R", RangeText(*e),
                         e->memory ? "*(memory)*" : e->signal, e->description);
    }
  }
  return out;
}

std::string ExportJson(const RegisterMap& map) {
  std::string out = "[\n";
  bool first = true;
  for (const RegisterEntry& e : map.entries) {
    out += first ? "  {" : ",\n  {";
    first = false;
    if (e.memory) {
      out += fmt::format(
          "\"name\": {}, \"kind\": \"memory\", \"table\": \"{}\", \"address\": {}, \"count\": {}, "
          "\"access\": \"{}\", \"description\": {}}}",
          JsonString(e.name), modbus::TableName(e.table), e.address, e.count,
          e.access == Access::kRW ? "RW" : "R", JsonString(e.description));
      continue;
    }
    out += fmt::format(
        "\"name\": {}, \"table\": \"{}\", \"address\": {}, \"type\": \"{}\", \"word_order\": "
        "\"{}\", \"scale\": {}, \"offset\": {}, \"unit\": {}, \"access\": \"{}\", \"min\": {}, "
        "\"max\": {}, \"description\": {}, \"signal\": {}}}",
        JsonString(e.name), modbus::TableName(e.table), e.address, modbus::TypeName(e.type),
        modbus::WordOrderName(e.word_order), e.scale, e.offset, JsonString(e.unit),
        e.access == Access::kRW ? "RW" : "R", e.min, e.max, JsonString(e.description),
        JsonString(e.signal));
  }
  out += "\n]\n";
  return out;
}

namespace {

// One MB_CLIENT request: a gap-free run of entries in one table, within the quantity limit.
struct Request {
  Table table;
  bool write;
  int address, length;
  std::vector<const RegisterEntry*> entries;
  std::string member;  // DB member name
};

std::vector<Request> PlanRequests(const RegisterMap& map) {
  std::vector<Request> out;
  std::vector<std::string> input_signals;  // read with FC04; FC03 mirrors of them are skipped
  for (const auto& e : map.entries) {
    if (e.table == Table::kInputRegister && !e.memory) input_signals.push_back(e.signal);
  }
  for (Table t : kTables) {
    std::vector<const RegisterEntry*> v;
    for (const auto& e : map.entries) {
      if (e.table == t) v.push_back(&e);
    }
    std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->address < b->address; });
    // Class of an entry: 0 read (R values, R memory), 1 write (RW values), 2 PLC scratch.
    auto cls = [](const RegisterEntry* e) {
      if (e->memory) return e->access == Access::kRW ? 2 : 0;
      return e->access == Access::kRW ? 1 : 0;
    };
    size_t i = 0;
    while (i < v.size()) {
      const int c = cls(v[i]);
      Request r{t, c == 1, v[i]->address, 0, {}, ""};
      const int limit = r.write ? modbus::MaxWriteQuantity(t) : modbus::MaxReadQuantity(t);
      while (i < v.size() && v[i]->address == r.address + r.length && cls(v[i]) == c &&
             (r.entries.empty() || r.length + v[i]->Width() <= limit)) {
        r.entries.push_back(v[i]);
        r.length += v[i]->Width();
        ++i;
      }
      const bool values =
          std::any_of(r.entries.begin(), r.entries.end(), [](auto* e) { return !e->memory; });
      if (c == 2 || !values) continue;  // PLC scratch memory is not part of the exchange
      const bool mirror =
          t == Table::kHoldingRegister && !r.write &&
          std::all_of(r.entries.begin(), r.entries.end(), [&](auto* e) {
            return e->memory || std::find(input_signals.begin(), input_signals.end(), e->signal) !=
                                    input_signals.end();
          });
      if (mirror) continue;  // an FC03 mirror of input registers the FB already reads
      const char* prefix = t == Table::kCoil            ? "coil"
                           : t == Table::kDiscreteInput ? "di"
                           : t == Table::kInputRegister ? "ir"
                                                        : "hr";
      r.member = fmt::format("{}_{}", prefix, r.address);
      out.push_back(std::move(r));
    }
  }
  return out;
}

std::string SclType(const RegisterEntry& e) {
  if (e.memory) {
    return fmt::format("Array[0..{}] of {}", e.count - 1,
                       modbus::IsBitTable(e.table) ? "Bool" : "Word");
  }
  const int w = modbus::TypeWidth(e.type);
  if (w > 1 && e.word_order != modbus::WordOrder::kABCD) {
    return fmt::format("Array[0..{}] of Word", w - 1);
  }
  switch (e.type) {
    case DataType::kBool:
      return "Bool";
    case DataType::kInt:
      return "Int";
    case DataType::kUint:
      return "UInt";
    case DataType::kDint:
      return "DInt";
    case DataType::kUdint:
      return "UDInt";
    case DataType::kReal:
      return "Real";
    case DataType::kLreal:
      return "LReal";
  }
  return "Word";
}

}  // namespace

std::string ExportTia(const RegisterMap& map, const std::string& source) {
  const std::vector<Request> reqs = PlanRequests(map);
  std::string out = fmt::format(
      "// AHC-HILS register map for TIA Portal (S7-1200 / S7-1500), generated by\n"
      "// `hils regmap export --format tia` from {}. Do not edit; regenerate.\n"
      "// Import: Project tree > External source files > Add new external file (this .scl),\n"
      "// then \"Generate blocks from source\". Call \"HILS_Exchange\" in a cyclic OB (e.g. 10 "
      "ms)\n"
      "// with its instance DB; set serverIp/serverPort to the gateway PC.\n"
      "// \"HILS_Map\" is a standard (non-optimized) DB laid out exactly like the registers, so\n"
      "// MB_CLIENT reads and writes it directly: REAL/UDINT members are ABCD (S7 byte order).\n"
      "// Members with another word order are Word arrays: swap words/bytes in the program.\n\n",
      source);
  out +=
      "DATA_BLOCK \"HILS_Map\"\n{ S7_Optimized_Access := 'FALSE' }\nVERSION : 0.1\n"
      "NON_RETAIN\n   STRUCT\n";
  for (const Request& r : reqs) {
    const auto addr = config::SiemensDataAddress(r.table, r.address);
    out +=
        fmt::format("      {} : Struct   // {} {}..{} ({}), MB_DATA_ADDR {}, {} {}\n", r.member,
                    modbus::TableName(r.table), r.address, r.address + r.length - 1,
                    r.write ? "PLC writes" : "PLC reads", addr ? fmt::format("{}", *addr) : "n/a",
                    r.length, modbus::IsBitTable(r.table) ? "bits" : "registers");
    for (const RegisterEntry* e : r.entries) {
      std::vector<std::string> notes;
      if (e->memory) notes.push_back("reserved");
      if (!e->unit.empty()) notes.push_back(e->unit);
      if (!e->memory && (e->scale != 1.0 || e->offset != 0.0)) {
        notes.push_back(fmt::format("value = raw * {} + {}", e->scale, e->offset));
      }
      if (!e->memory && e->access == Access::kRW) notes.push_back(RangeText(*e));
      if (!e->description.empty()) notes.push_back(e->description);
      out +=
          fmt::format("         {} : {};   // {}\n", e->name, SclType(*e), fmt::join(notes, "; "));
    }
    out += "      END_STRUCT;\n";
  }
  out += "   END_STRUCT;\nBEGIN\nEND_DATA_BLOCK\n\n";

  out +=
      "FUNCTION_BLOCK \"HILS_Exchange\"\n{ S7_Optimized_Access := 'TRUE' }\nVERSION : 0.1\n"
      "   VAR_INPUT\n"
      "      enable : Bool;   // TRUE: run the request sequence continuously\n"
      "      serverIp : Array[1..4] of Byte;   // gateway address, e.g. 192.168.0.10\n"
      "      serverPort : UInt := 1502;\n"
      "      hwInterface : HW_ANY := 64;   // PROFINET interface hardware id\n"
      "   END_VAR\n"
      "   VAR_OUTPUT\n"
      "      cycles : UDInt;   // completed request sequences\n"
      "      errors : UDInt;   // failed requests\n"
      "      lastStatus : Word;   // MB_CLIENT STATUS of the last failed request\n"
      "   END_VAR\n"
      "   VAR\n"
      "      client {InstructionName := 'MB_CLIENT'; LibVersion := '3.1'} : MB_CLIENT;\n"
      "      connect : TCON_IP_v4;\n"
      "      step : Int;\n"
      "   END_VAR\n\nBEGIN\n"
      "   #connect.InterfaceId := #hwInterface;\n"
      "   #connect.ID := 1;\n"
      "   #connect.ConnectionType := 11;   // TCP\n"
      "   #connect.ActiveEstablished := TRUE;\n"
      "   #connect.RemoteAddress.ADDR := #serverIp;\n"
      "   #connect.RemotePort := #serverPort;\n"
      "   #connect.LocalPort := 0;\n\n"
      "   CASE #step OF\n";
  int step = 0;
  for (const Request& r : reqs) {
    const auto addr = config::SiemensDataAddress(r.table, r.address);
    if (!addr) {
      out += fmt::format("      // {}: address {} is beyond MB_MODE 0/1 range; use MB_MODE 10x\n",
                         r.member, r.address);
      continue;
    }
    out += fmt::format(
        "      {}:  // {} {} {}..{}\n"
        "         #client(REQ := #enable, DISCONNECT := FALSE, MB_MODE := {}, MB_DATA_ADDR := {},\n"
        "                 MB_DATA_LEN := {}, MB_DATA_PTR := \"HILS_Map\".{}, CONNECT := "
        "#connect);\n",
        step, r.write ? "write" : "read", modbus::TableName(r.table), r.address,
        r.address + r.length - 1, r.write ? 1 : 0, *addr, r.length, r.member);
    ++step;
  }
  out += fmt::format(
      "   END_CASE;\n\n"
      "   IF #client.DONE OR #client.ERROR THEN\n"
      "      IF #client.ERROR THEN\n"
      "         #errors := #errors + 1;\n"
      "         #lastStatus := #client.STATUS;\n"
      "      END_IF;\n"
      "      #step := #step + 1;\n"
      "      IF #step >= {} THEN\n"
      "         #step := 0;\n"
      "         #cycles := #cycles + 1;\n"
      "      END_IF;\n"
      "   END_IF;\n"
      "END_FUNCTION_BLOCK\n",
      step);
  return out;
}

}  // namespace hils::gateway
