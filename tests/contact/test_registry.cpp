// The contact-model registry table: rows, look-up by name and compile-time dispatch.
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>

#include <gtest/gtest.h>

#include <string>

using namespace graintrace::contact;

TEST(Registry, TableListsModelsWithStateAndDescription) {
  ASSERT_EQ(k_models.size(), 2u);
  EXPECT_EQ(k_models[0].name, "linear");
  EXPECT_EQ(k_models[1].name, "hertz_mindlin");
  for (const ModelInfo& m : k_models) {
    EXPECT_FALSE(m.description.empty());
    EXPECT_FALSE(m.state.empty());
  }
  EXPECT_EQ(find_model("hertz_mindlin"), 1u);
  EXPECT_THROW((void)find_model("jaeger"), graintrace::Error);
}

TEST(Registry, DispatchInstantiatesTheNamedModel) {
  const std::string name = dispatch_model(find_model("linear"), []<class M>(M) { return std::string(M::name); });
  EXPECT_EQ(name, "linear");
}
