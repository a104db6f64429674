// The contact-model registry table: rows, parameters and history fields, look-up by name,
// laws built with defaults and checked against the rows' ranges, compile-time dispatch.
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>

#include <gtest/gtest.h>

#include <string>

using namespace graintrace::contact;

TEST(Registry, TableListsModelsWithParametersAndHistory) {
  ASSERT_EQ(k_models.size(), 3u);
  EXPECT_EQ(k_models[0].name, "linear");
  EXPECT_EQ(k_models[1].name, "hertz_mindlin");
  EXPECT_EQ(k_models[2].name, "jager");
  for (const ModelInfo& m : k_models) {
    EXPECT_FALSE(m.description.empty());
    EXPECT_FALSE(m.parameters.empty());
    EXPECT_GT(m.history_width, 0u);
    std::size_t width = 0;
    for (const HistoryField& f : m.history) width += static_cast<std::size_t>(f.width);
    EXPECT_EQ(width, m.history_width);
  }
  EXPECT_EQ(find_model("jager"), 2u);
  EXPECT_THROW((void)find_model("jaeger"), graintrace::Error);
}

TEST(Registry, LawFillsDefaultsAndChecksRanges) {
  const ContactLaw law = make_law("hertz_mindlin", {{"friction", 0.3}}, "test");
  EXPECT_EQ(law.value("friction"), 0.3);
  EXPECT_EQ(law.value("shear_modulus"), 29.0e9);
  EXPECT_EQ(law.value("normal_damping_ratio"), 0.0);  // damping terms compose with every model
  EXPECT_FALSE(law.has("linear_normal_stiffness"));
  EXPECT_THROW((void)make_law("hertz_mindlin", {{"linear_normal_stiffness", 1.0}}, "test"), graintrace::Error);
  EXPECT_THROW((void)make_law("hertz_mindlin", {{"shear_modulus", 0.0}}, "test"), graintrace::Error);
  EXPECT_THROW((void)make_law("hertz_mindlin", {{"poisson_ratio", 0.5}}, "test"), graintrace::Error);
  EXPECT_THROW((void)make_law("jager", {{"jager_max_legs", 2.5}}, "test"), graintrace::Error);
  EXPECT_THROW((void)make_law("jager", {{"jager_max_legs", 40.0}}, "test"), graintrace::Error);
  // Every parameter is declared once across the table (shared names have one row).
  const auto& all = law_parameters();
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j) EXPECT_NE(all[i].name, all[j].name);
}

TEST(Registry, DispatchInstantiatesTheNamedModel) {
  const std::string name = dispatch_model(find_model("jager"), []<class M>(M) { return std::string(M::name); });
  EXPECT_EQ(name, "jager");
}
