// Setting domains and relations: what each accepts, what it refuses and how it says so.
#include <gtest/gtest.h>

#include "framework/errors.h"
#include "framework/settings.h"

namespace lobatto {
namespace {

std::string refusal(const SettingDomain& d, const std::string& value) {
  try {
    d.check("s", value);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SettingDomain, IntervalEndsAreOpenOrClosedAsDeclared) {
  using D = SettingDomain;
  const D closed = D::interval(0, 1), open = D::interval(0, 1, D::Ends::open);
  EXPECT_EQ(refusal(closed, "0"), "");
  EXPECT_EQ(refusal(closed, "1"), "");
  EXPECT_EQ(refusal(open, "0"), "setting 's' must be in (0, 1), got 0");
  EXPECT_EQ(refusal(open, "1"), "setting 's' must be in (0, 1), got 1");
  EXPECT_EQ(refusal(open, "0.5"), "");
  EXPECT_EQ(refusal(D::interval(0, 1, D::Ends::open_lower), "1"), "");
  EXPECT_EQ(refusal(D::interval(0, 1, D::Ends::open_upper), "1"), "setting 's' must be in [0, 1), got 1");
  EXPECT_EQ(refusal(D::positive(), "0"), "setting 's' must be positive, got 0");
  EXPECT_EQ(refusal(D::positive(), "1e-300"), "");
  EXPECT_EQ(refusal(D::above(1), "1"), "setting 's' must be above 1, got 1");
  EXPECT_EQ(refusal(D::at_least(1), "1"), "");
  EXPECT_EQ(refusal(D::at_least(1), "0.5"), "setting 's' must be at least 1, got 0.5");
}

TEST(SettingDomain, NumbersMustParseAndBeFinite) {
  const SettingDomain d = SettingDomain::positive();
  EXPECT_EQ(refusal(d, "abc"), "setting 's' must be a finite number, got 'abc'");
  EXPECT_EQ(refusal(d, "1x"), "setting 's' must be a finite number, got '1x'");
  EXPECT_EQ(refusal(d, "inf"), "setting 's' must be a finite number, got 'inf'");
  EXPECT_EQ(refusal(d, "nan"), "setting 's' must be a finite number, got 'nan'");
  EXPECT_EQ(refusal(SettingDomain::number(), "-1e300"), "");
}

TEST(SettingDomain, IntegersWordsFlagsAndText) {
  using D = SettingDomain;
  EXPECT_EQ(refusal(D::integer(1, 3), "2"), "");
  EXPECT_EQ(refusal(D::integer(1, 3), "4"), "setting 's' must be an integer in [1, 3], got 4");
  EXPECT_EQ(refusal(D::integer(1, 3), "2.5"), "setting 's' must be an integer, got '2.5'");
  EXPECT_EQ(refusal(D::one_of({"a", "b"}), "b"), "");
  EXPECT_EQ(refusal(D::one_of({"a", "b"}), "c"), "setting 's' must be one of a, b, got 'c'");
  EXPECT_EQ(refusal(D::boolean(), "on"), "");
  EXPECT_EQ(refusal(D::boolean(), "maybe"), "setting 's' must be true or false, got 'maybe'");
  EXPECT_EQ(refusal(D{}, "anything at all"), "");
}

TEST(SettingDomain, ReasonAndShownTextArePrinted) {
  const SettingDomain d = SettingDomain::interval(0, 1.0 / 6.0, SettingDomain::Ends::open_lower)
                              .shown_as("(0, 1/6]")
                              .because("why");
  EXPECT_EQ(d.describe(), "in (0, 1/6] (why)");
  EXPECT_EQ(refusal(d, "0.2"), "setting 's' must be in (0, 1/6] (why), got 0.2");
}

TEST(Settings, CheckCoversDefaultsAndRelations) {
  Settings s({{"lo", "1", "", SettingDomain::positive()}, {"hi", "2", "", SettingDomain::positive()}});
  const std::vector<SettingRelation> relations = {
      {"hi must exceed lo", {"hi", "lo"}, [](const Settings& v) { return v.number("hi") > v.number("lo"); }}};
  EXPECT_NO_THROW(s.check(relations));
  s.set("lo", "3");
  try {
    s.check(relations);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "settings: hi must exceed lo, got hi=2, lo=3");
  }
  s.set("lo", "-1");  // a setting's own domain comes before the relations
  EXPECT_THROW(
      {
        try {
          s.check(relations);
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "setting 'lo' must be positive, got -1");
          throw;
        }
      },
      InputError);
  Settings bad_default({{"x", "0", "", SettingDomain::positive()}});
  EXPECT_THROW(bad_default.check(), InputError);
}

}  // namespace
}  // namespace lobatto
