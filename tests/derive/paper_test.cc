// The paper against the derivation (derive/biped/paper.h): what the comparison
// finds on the paper's robot, computed apart from its text, and the text made
// from the findings alone.
#include <bipedgen/derive/biped/paper.h>

#include <gtest/gtest.h>

#include <string>

#include <bipedgen/model/robot_loader.h>

namespace bipedgen::biped {
namespace {

class PaperTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    robot_ = new model::RobotModel(model::LoadRobot(std::string(BIPEDGEN_SOURCE_DIR) + "/robots/trojnacki2011.urdf"));
    derivation_ = new BipedDerivation(DeriveBiped(*robot_));
    findings_ = new PaperFindings(ComputePaperFindings(*derivation_, *robot_, WalkSamples{}));
  }
  static void TearDownTestSuite() {
    delete findings_;
    delete derivation_;
    delete robot_;
  }

  static const PaperRow* Row(const std::string& equation) {
    for (const PaperRow& r : findings_->rows)
      if (r.equation == equation) return &r;
    return nullptr;
  }

  static model::RobotModel* robot_;
  static BipedDerivation* derivation_;
  static PaperFindings* findings_;
};
model::RobotModel* PaperTest::robot_ = nullptr;
BipedDerivation* PaperTest::derivation_ = nullptr;
PaperFindings* PaperTest::findings_ = nullptr;

// The print's errors are found, and their corrections agree (docs/model.md, errata).
TEST_F(PaperTest, FindsThePrintsErrorsAndAgreesWithTheRest) {
  struct Expected {
    const char* equation;
    bool agrees;
  };
  for (const Expected& e : {Expected{"(2a) l2 term", true}, Expected{"(2b) l2 term", false},
                            Expected{"(2b) l5 term", false}, Expected{"(2b) l5 term, corrected (docs/model.md)", true},
                            Expected{"(5a, 5b) ZMP from all point masses", true}, Expected{"(6) ZMP from the CG", true},
                            Expected{"(16) F_Zs1, F_Zs2 as reactions (positive up)", true},
                            Expected{"(18) dx_s2 given dx_s1", false}, Expected{"(20b) dy_k as printed", false}}) {
    const PaperRow* r = Row(e.equation);
    ASSERT_NE(r, nullptr) << e.equation;
    EXPECT_EQ(r->agrees, e.agrees) << e.equation << ": " << r->max_abs_difference << " " << r->note;
    EXPECT_EQ(r->note.empty(), e.agrees) << e.equation << ": a disagreement is named, an agreement is not";
  }
  EXPECT_FALSE(findings_->walk);
  EXPECT_TRUE(findings_->singular);
  EXPECT_EQ(findings_->urdf_file, "trojnacki2011.urdf");
}

TEST_F(PaperTest, TheDocumentIsMadeFromTheFindingsAlone) {
  const std::string text = RenderPaperFindings(*findings_);
  for (const PaperRow& r : findings_->rows)
    EXPECT_NE(text.find("| " + r.equation + " |"), std::string::npos) << r.equation;
  EXPECT_EQ(text.find("Along the"), std::string::npos);  // no walk, no distance along it

  PaperFindings with_walk = *findings_;
  with_walk.walk = PaperFindings::WalkDistance{"test walk", 3, 0.002, 0.001, 0.0015, 0.0012};
  EXPECT_NE(RenderPaperFindings(with_walk).find("Along the test walk (3 samples), (6) is 2.00 mm from (5) at most "
                                                "(1.00 mm in x, 1.50 mm in y), 1.20 mm RMS."),
            std::string::npos);

  const PaperComparison both = ComparePaper(*derivation_, *robot_, WalkSamples{});
  EXPECT_EQ(both.markdown, text);
  ASSERT_EQ(both.rows.size(), findings_->rows.size());
}

}  // namespace
}  // namespace bipedgen::biped
