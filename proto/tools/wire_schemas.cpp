// Writes proto/schema/<type>.json for every wire message type of the catalog (the schemas are
// generated from the C++ field lists, so they cannot drift; test_proto checks they are current).
// Usage: actionpool_wire_schemas OUTPUT_DIR
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "actionpool/proto/wire/catalog.hpp"

int main(int argc, char** argv) {
  namespace wire = actionpool::proto::wire;
  if (argc != 2) {
    std::cerr << "usage: actionpool_wire_schemas OUTPUT_DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  std::set<std::string> written;
  for (const wire::TypeInfo& t : wire::catalog()) {
    if (!written.insert(t.schema).second) continue;
    std::ofstream out(dir / (t.schema + ".json"));
    out << wire::schema_document(t).dump(2) << "\n";
    if (!out) {
      std::cerr << "cannot write " << (dir / (t.schema + ".json")).string() << "\n";
      return 1;
    }
  }
  std::cout << "wrote " << written.size() << " schemas to " << dir.string() << "\n";
  return 0;
}
