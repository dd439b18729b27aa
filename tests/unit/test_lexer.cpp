// Lexer: token kinds, 1-based positions, keywords, numbers, strings, comments, errors.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lang/lexer.h"
#include "lang/token.h"

namespace {

using namespace tg;

std::vector<Tok> kindsOf(const std::vector<Token>& toks) {
  std::vector<Tok> k;
  for (const Token& t : toks) k.push_back(t.kind);
  return k;
}

std::vector<Tok> kinds(std::string_view src) { return kindsOf(lex(src, 0)); }

std::string kindNames(const std::vector<Tok>& ks) {
  std::string s;
  for (Tok k : ks) {
    if (!s.empty()) s += " ";
    s += tokName(k);
  }
  return s;
}

#define EXPECT_KINDS(src, ...)                                   \
  do {                                                           \
    std::vector<Tok> expected_{__VA_ARGS__};                     \
    std::vector<Tok> actual_ = kinds(src);                       \
    EXPECT_EQ(actual_, expected_) << "source: " << (src) << "\n" \
                                  << "  got: " << kindNames(actual_) << "\n"  \
                                  << "  want: " << kindNames(expected_);      \
  } while (0)

void expectPos(const Token& t, int line, int col, int endLine, int endCol) {
  EXPECT_EQ(t.pos.line, line) << tokName(t.kind) << " '" << t.text << "'";
  EXPECT_EQ(t.pos.col, col) << tokName(t.kind) << " '" << t.text << "'";
  EXPECT_EQ(t.end.line, endLine) << tokName(t.kind) << " '" << t.text << "'";
  EXPECT_EQ(t.end.col, endCol) << tokName(t.kind) << " '" << t.text << "'";
}

// ------------------------------------------------------------------ positions

TEST(Lexer, EmptyInputIsJustEnd) {
  auto toks = lex("", 0);
  ASSERT_EQ(toks.size(), 1u);
  EXPECT_EQ(toks[0].kind, Tok::End);
  EXPECT_EQ(toks[0].pos.line, 1);
  EXPECT_EQ(toks[0].pos.col, 1);

  toks = lex("  \n\t\r\n  ", 0);
  ASSERT_EQ(toks.size(), 1u);
  EXPECT_EQ(toks[0].kind, Tok::End);
}

TEST(Lexer, PositionsAreOneBasedLineAndColumn) {
  //                 1234567890123
  auto toks = lex("int x = 42;\n  print(xy);\n", 0);
  ASSERT_EQ(toks.size(), 11u);
  EXPECT_EQ(kindsOf(toks), (std::vector<Tok>{Tok::Ident, Tok::Ident, Tok::Assign, Tok::Int, Tok::Semicolon,
                                             Tok::Print, Tok::LParen, Tok::Ident, Tok::RParen,
                                             Tok::Semicolon, Tok::End}));
  expectPos(toks[0], 1, 1, 1, 3);    // int
  expectPos(toks[1], 1, 5, 1, 5);    // x
  expectPos(toks[2], 1, 7, 1, 7);    // =
  expectPos(toks[3], 1, 9, 1, 10);   // 42
  expectPos(toks[4], 1, 11, 1, 11);  // ;
  expectPos(toks[5], 2, 3, 2, 7);    // print
  expectPos(toks[6], 2, 8, 2, 8);    // (
  expectPos(toks[7], 2, 9, 2, 10);   // xy
  expectPos(toks[8], 2, 11, 2, 11);  // )
  expectPos(toks[9], 2, 12, 2, 12);  // ;
  EXPECT_EQ(toks[10].pos.line, 3);
  EXPECT_EQ(toks[10].pos.col, 1);
  EXPECT_EQ(toks[0].text, "int");
  EXPECT_EQ(toks[3].ival, 42);
}

TEST(Lexer, TwoCharacterTokensSpanTwoColumns) {
  auto toks = lex("a->b::c ** d", 0);
  ASSERT_EQ(toks.size(), 8u);
  EXPECT_EQ(toks[1].kind, Tok::Arrow);
  expectPos(toks[1], 1, 2, 1, 3);
  EXPECT_EQ(toks[3].kind, Tok::ColonColon);
  expectPos(toks[3], 1, 5, 1, 6);
  EXPECT_EQ(toks[5].kind, Tok::StarStar);
  expectPos(toks[5], 1, 9, 1, 10);
  expectPos(toks[6], 1, 12, 1, 12);
}

TEST(Lexer, FileIndexIsStampedOnEveryToken) {
  auto toks = lex("x = 1;", 7);
  for (const Token& t : toks) {
    EXPECT_EQ(t.pos.file, 7);
    EXPECT_EQ(t.end.file, 7);
  }
}

TEST(Lexer, CrLfAndTabsAreWhitespace) {
  auto toks = lex("a\r\n\tb", 0);
  ASSERT_EQ(toks.size(), 3u);
  EXPECT_EQ(toks[1].kind, Tok::Ident);
  EXPECT_EQ(toks[1].text, "b");
  EXPECT_EQ(toks[1].pos.line, 2);
  EXPECT_EQ(toks[1].pos.col, 2);  // columns count bytes: the tab is one
}

// ------------------------------------------------------------------ keywords

TEST(Lexer, EveryKeywordIsReserved) {
  const std::vector<std::pair<const char*, Tok>> kw = {
#define TG_KW_PAIR(name, text) {text, Tok::name},
      TG_KEYWORDS(TG_KW_PAIR)
#undef TG_KW_PAIR
  };
  ASSERT_EQ(kw.size(), 31u);  // the list of docs/language.md section 1
  for (const auto& [text, kind] : kw) {
    auto toks = lex(text, 0);
    ASSERT_EQ(toks.size(), 2u) << text;
    EXPECT_EQ(toks[0].kind, kind) << text;
    EXPECT_EQ(toks[0].text, text);
    EXPECT_EQ(toks[1].kind, Tok::End);
  }
}

TEST(Lexer, KeywordPrefixesAndContextualWordsAreIdentifiers) {
  for (const char* word : {"iffy", "byte", "true_count", "nonesuch", "format", "tests", "Import",
                           "IF", "int", "double", "array", "collection", "table", "zip",
                           "enumerate", "grid", "init", "self", "empty", "_x1", "whence",
                           "asx", "toString"}) {
    auto toks = lex(word, 0);
    ASSERT_EQ(toks.size(), 2u) << word;
    EXPECT_EQ(toks[0].kind, Tok::Ident) << word;
    EXPECT_EQ(toks[0].text, word);
  }
}

TEST(Lexer, KeywordsInsideStatements) {
  EXPECT_KINDS("for i from 0 through n by 2 when (i > 1) { }", Tok::For, Tok::Ident, Tok::From,
               Tok::Int, Tok::Through, Tok::Ident, Tok::By, Tok::Int, Tok::When, Tok::LParen,
               Tok::Ident, Tok::Gt, Tok::Int, Tok::RParen, Tok::LBrace, Tok::RBrace, Tok::End);
  EXPECT_KINDS("func cached f() -> none", Tok::Func, Tok::Cached, Tok::Ident, Tok::LParen,
               Tok::RParen, Tok::Arrow, Tok::None, Tok::End);
}

TEST(Lexer, AllPunctuation) {
  EXPECT_KINDS("( ) [ ] { } , ; : :: . -> @ | = + - * / % ** == != < <= > >= && || !",
               Tok::LParen, Tok::RParen, Tok::LBracket, Tok::RBracket, Tok::LBrace, Tok::RBrace,
               Tok::Comma, Tok::Semicolon, Tok::Colon, Tok::ColonColon, Tok::Dot, Tok::Arrow,
               Tok::At, Tok::Pipe, Tok::Assign, Tok::Plus, Tok::Minus, Tok::Star, Tok::Slash,
               Tok::Percent, Tok::StarStar, Tok::Eq, Tok::Ne, Tok::Lt, Tok::Le, Tok::Gt, Tok::Ge,
               Tok::AndAnd, Tok::OrOr, Tok::Bang, Tok::End);
  // maximal munch without spaces
  EXPECT_KINDS("a<=b>=c==d!=e***f", Tok::Ident, Tok::Le, Tok::Ident, Tok::Ge, Tok::Ident, Tok::Eq,
               Tok::Ident, Tok::Ne, Tok::Ident, Tok::StarStar, Tok::Star, Tok::Ident, Tok::End);
  EXPECT_KINDS("x=-1", Tok::Ident, Tok::Assign, Tok::Minus, Tok::Int, Tok::End);
}

TEST(Lexer, UnexpectedCharactersAreErrorTokens) {
  auto toks = lex("a # b", 0);
  ASSERT_EQ(toks.size(), 4u);
  EXPECT_EQ(toks[1].kind, Tok::Error);
  EXPECT_NE(toks[1].text.find("'#'"), std::string::npos) << toks[1].text;
  EXPECT_EQ(toks[1].pos.col, 3);
  EXPECT_EQ(toks[2].kind, Tok::Ident);  // lexing goes on after the error

  toks = lex("a & b", 0);  // a single '&' is not an operator
  ASSERT_EQ(toks.size(), 4u);
  EXPECT_EQ(toks[1].kind, Tok::Error);

  toks = lex("x \xc3\xa9", 0);  // non-ASCII bytes
  ASSERT_GE(toks.size(), 3u);
  EXPECT_EQ(toks[1].kind, Tok::Error);
  EXPECT_EQ(toks.back().kind, Tok::End);
}

// ------------------------------------------------------------------ numbers

TEST(Lexer, IntegerFollowedByMethodIsIntDotIdent) {
  auto toks = lex("2.toString()", 0);
  ASSERT_EQ(kindsOf(toks), (std::vector<Tok>{Tok::Int, Tok::Dot, Tok::Ident, Tok::LParen, Tok::RParen,
                                             Tok::End}));
  EXPECT_EQ(toks[0].ival, 2);
  expectPos(toks[0], 1, 1, 1, 1);
  expectPos(toks[1], 1, 2, 1, 2);
  EXPECT_EQ(toks[2].text, "toString");
  expectPos(toks[2], 1, 3, 1, 10);
}

TEST(Lexer, DoubleLiterals) {
  const std::vector<std::pair<const char*, double>> cases = {
      {"3.5", 3.5}, {".5", 0.5},     {"1e-3", 1e-3}, {"2.5e2", 250.0}, {"1E3", 1000.0},
      {"1e+2", 100.0}, {"5.", 5.0}, {"0.0", 0.0},   {"123.456", 123.456}, {"1.5E-2", 0.015}};
  for (const auto& [text, value] : cases) {
    auto toks = lex(text, 0);
    ASSERT_EQ(toks.size(), 2u) << text;
    EXPECT_EQ(toks[0].kind, Tok::Double) << text;
    EXPECT_DOUBLE_EQ(toks[0].dval, value) << text;
    EXPECT_EQ(toks[0].pos.col, 1);
    EXPECT_EQ(toks[0].end.col, static_cast<int>(std::string(text).size())) << text;
  }
}

TEST(Lexer, IntegerLiterals) {
  auto toks = lex("0 7 0042 9223372036854775807", 0);
  ASSERT_EQ(toks.size(), 5u);
  EXPECT_EQ(toks[0].kind, Tok::Int);
  EXPECT_EQ(toks[0].ival, 0);
  EXPECT_EQ(toks[1].ival, 7);
  EXPECT_EQ(toks[2].ival, 42);
  EXPECT_EQ(toks[3].kind, Tok::Int);
  EXPECT_EQ(toks[3].ival, std::numeric_limits<int64_t>::max());
}

TEST(Lexer, IntegerOverflowIsAnErrorToken) {
  for (const char* text : {"9223372036854775808", "18446744073709551616", "99999999999999999999999"}) {
    auto toks = lex(text, 0);
    ASSERT_EQ(toks.size(), 2u) << text;
    EXPECT_EQ(toks[0].kind, Tok::Error) << text;
    EXPECT_NE(toks[0].text.find("64-bit"), std::string::npos) << toks[0].text;
    EXPECT_EQ(toks[0].pos.col, 1);
    EXPECT_EQ(toks[1].kind, Tok::End);
  }
  // the rest of the line still lexes
  EXPECT_KINDS("x = 9223372036854775808 + 1;", Tok::Ident, Tok::Assign, Tok::Error, Tok::Plus,
               Tok::Int, Tok::Semicolon, Tok::End);
  // a double of that size is fine
  auto toks = lex("9223372036854775808.0", 0);
  EXPECT_EQ(toks[0].kind, Tok::Double);
}

TEST(Lexer, NumberRunningIntoLettersIsAnError) {
  auto toks = lex("12abc + 1", 0);
  ASSERT_EQ(toks.size(), 4u);
  EXPECT_EQ(toks[0].kind, Tok::Error);
  EXPECT_EQ(toks[1].kind, Tok::Plus);
  EXPECT_EQ(toks[2].kind, Tok::Int);
}

TEST(Lexer, ExponentNeedsDigits) {
  // `1e` is not a complete exponent: the number ends and the letters make it invalid
  auto toks = lex("1e", 0);
  EXPECT_EQ(toks[0].kind, Tok::Error);
  // a '|' is not an exponent sign (deviation #5)
  toks = lex("1e|2", 0);
  EXPECT_EQ(toks[0].kind, Tok::Error);
}

TEST(Lexer, DotAloneAndMemberAccessOnDouble) {
  EXPECT_KINDS("a.b", Tok::Ident, Tok::Dot, Tok::Ident, Tok::End);
  EXPECT_KINDS("x.5", Tok::Ident, Tok::Double, Tok::End);  // `.5` is a literal
  EXPECT_KINDS("2.5.floor()", Tok::Double, Tok::Dot, Tok::Ident, Tok::LParen, Tok::RParen, Tok::End);
  EXPECT_KINDS("[1.0, 2.0 @ 3.0]", Tok::LBracket, Tok::Double, Tok::Comma, Tok::Double, Tok::At,
               Tok::Double, Tok::RBracket, Tok::End);
}

// ------------------------------------------------------------------ strings

TEST(Lexer, StringLiteralDecodesEscapes) {
  auto toks = lex(R"(s = "a\nb\tc\"q\"\\end";)", 0);
  ASSERT_EQ(toks.size(), 5u);
  ASSERT_EQ(toks[2].kind, Tok::String);
  EXPECT_EQ(toks[2].text, "a\nb\tc\"q\"\\end");
  EXPECT_EQ(toks[2].pos.col, 5);   // the opening quote
  EXPECT_EQ(toks[2].end.col, 23);  // the closing quote
  EXPECT_EQ(toks[3].kind, Tok::Semicolon);
  EXPECT_EQ(toks[3].pos.col, 24);
}

TEST(Lexer, EmptyStringAndCommentMarkersInside) {
  auto toks = lex(R"("" "// not a comment" "/* nor this */")", 0);
  ASSERT_EQ(toks.size(), 4u);
  EXPECT_EQ(toks[0].kind, Tok::String);
  EXPECT_EQ(toks[0].text, "");
  EXPECT_EQ(toks[1].kind, Tok::String);
  EXPECT_EQ(toks[1].text, "// not a comment");
  EXPECT_EQ(toks[2].kind, Tok::String);
  EXPECT_EQ(toks[2].text, "/* nor this */");
}

TEST(Lexer, UnknownEscapeIsAnError) {
  auto toks = lex(R"(x = "a\qb"; y)", 0);
  ASSERT_GE(toks.size(), 4u);
  EXPECT_EQ(toks[2].kind, Tok::Error);
  EXPECT_NE(toks[2].text.find("escape"), std::string::npos) << toks[2].text;
  EXPECT_EQ(toks[2].pos.col, 5);
  // recovery skips to the closing quote
  EXPECT_EQ(toks[3].kind, Tok::Semicolon);
  EXPECT_EQ(toks[4].kind, Tok::Ident);
}

TEST(Lexer, UnterminatedStringAtEndOfLine) {
  auto toks = lex("x = \"abc\nprint(1);", 0);
  ASSERT_EQ(kindsOf(toks), (std::vector<Tok>{Tok::Ident, Tok::Assign, Tok::Error, Tok::Print,
                                             Tok::LParen, Tok::Int, Tok::RParen, Tok::Semicolon,
                                             Tok::End}));
  EXPECT_EQ(toks[2].text, "unterminated string literal");
  EXPECT_EQ(toks[2].pos.line, 1);
  EXPECT_EQ(toks[2].pos.col, 5);  // reported where it starts
  EXPECT_EQ(toks[3].pos.line, 2);
  EXPECT_EQ(toks[3].pos.col, 1);
}

TEST(Lexer, UnterminatedStringAtEndOfInput) {
  auto toks = lex("\"abc", 0);
  ASSERT_EQ(toks.size(), 2u);
  EXPECT_EQ(toks[0].kind, Tok::Error);
  EXPECT_EQ(toks[0].text, "unterminated string literal");
  EXPECT_EQ(toks[1].kind, Tok::End);
  // a trailing backslash does not read past the end
  toks = lex("\"abc\\", 0);
  EXPECT_EQ(toks[0].kind, Tok::Error);
  EXPECT_EQ(toks.back().kind, Tok::End);
}

// ------------------------------------------------------------------ comments

TEST(Lexer, CommentsAreSkipped) {
  auto toks = lex("a // line comment ; ( \"\n/* block\n comment */ b /**/ c // end", 0);
  ASSERT_EQ(toks.size(), 4u);
  EXPECT_EQ(toks[0].text, "a");
  EXPECT_EQ(toks[1].text, "b");
  EXPECT_EQ(toks[1].pos.line, 3);
  EXPECT_EQ(toks[1].pos.col, 13);
  EXPECT_EQ(toks[2].text, "c");
  EXPECT_EQ(toks[2].pos.col, 20);
  EXPECT_EQ(toks[3].kind, Tok::End);
}

TEST(Lexer, BlockCommentsDoNotNest) {
  EXPECT_KINDS("/* a /* b */ c */", Tok::Ident, Tok::Star, Tok::Slash, Tok::End);
}

TEST(Lexer, SlashIsDivisionOutsideComments) {
  EXPECT_KINDS("a / b", Tok::Ident, Tok::Slash, Tok::Ident, Tok::End);
  EXPECT_KINDS("a/ /b", Tok::Ident, Tok::Slash, Tok::Slash, Tok::Ident, Tok::End);
}

TEST(Lexer, UnterminatedBlockComment) {
  auto toks = lex("x\n  /* never\n closed", 0);
  ASSERT_EQ(kindsOf(toks), (std::vector<Tok>{Tok::Ident, Tok::Error, Tok::End}));
  EXPECT_EQ(toks[1].text, "unterminated comment");
  EXPECT_EQ(toks[1].pos.line, 2);  // where the comment starts
  EXPECT_EQ(toks[1].pos.col, 3);
}

}  // namespace
