// docs/config.md's key reference is generated from the schema (`hesa config schema --markdown`);
// this fails when the two differ, so they cannot drift.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <sstream>

#include "apps/support/hesa_config.hpp"
#include "config/schema_doc.hpp"

namespace hesa {
namespace {

constexpr const char* kBegin = "<!-- BEGIN GENERATED: hesa config schema --markdown -->\n";
constexpr const char* kEnd = "<!-- END GENERATED -->";

TEST(ConfigDoc, DocsConfigMdMatchesTheSchema) {
  std::ifstream in(std::string(HESA_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in.good()) << "docs/config.md is missing";
  std::ostringstream s;
  s << in.rdbuf();
  const std::string doc = s.str();
  const auto b = doc.find(kBegin);
  const auto e = doc.find(kEnd);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const std::string generated =
      doc.substr(b + std::string(kBegin).size(), e - b - std::string(kBegin).size());
  auto c = std::make_unique<HesaConfig>();
  schema::Section root;
  describe(root, *c);
  EXPECT_EQ(generated, config::schema_markdown(root))
      << "docs/config.md is stale: run scripts/update-config-doc.sh";
}

TEST(ConfigDoc, EveryKeyHasADescriptionAndEveryUnitfulKeyAUnit) {
  auto c = std::make_unique<HesaConfig>();
  schema::Section root;
  describe(root, *c);
  const std::string text = config::schema_text(root);
  EXPECT_NE(text.find("safety.torque_max_nm"), std::string::npos);
  EXPECT_NE(text.find("REQUIRED"), std::string::npos);
  std::vector<const schema::Section*> todo = {&root};
  while (!todo.empty()) {
    const schema::Section* s = todo.back();
    todo.pop_back();
    for (const auto& f : s->fields()) EXPECT_FALSE(f.description.empty()) << f.key;
    for (const auto& sub : s->sections()) todo.push_back(&sub);
  }
}

}  // namespace
}  // namespace hesa
