// SPDX-License-Identifier: GPL-3.0-or-later
// The dictionary syntax: every element of the subset we read, and every syntax error.
#include "TestSupport.hpp"

#include "core/Dictionary.hpp"

using namespace conflux;
using conflux::test::contains;
using conflux::test::inputError;
using conflux::test::TempDir;

TEST(DictionaryParser, ReadsKeyValueEntries) {
    const Dictionary d = Dictionary::readString("dimension 2;\nname   damBreak;\n", "pointCloudDict");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"dimension", "name"}));
    EXPECT_EQ(d.get<int>("dimension"), 2);
    EXPECT_EQ(d.get<std::string>("name"), "damBreak");
    EXPECT_EQ(d.whereOf("name").line, 2);
    EXPECT_EQ(d.whereOf("name").file, "pointCloudDict");
}

TEST(DictionaryParser, ReadsEntriesOfSeveralTokens) {
    const Dictionary d = Dictionary::readString("internalField uniform (0 0 0);\n");
    const Entry& e = d.entry("internalField");
    ASSERT_EQ(e.tokens.size(), 2u);
    EXPECT_EQ(e.tokens[0].kind, Token::Kind::word);
    EXPECT_EQ(e.tokens[0].text, "uniform");
    EXPECT_EQ(e.tokens[1].kind, Token::Kind::list);
    EXPECT_EQ(e.tokens[1].str(), "(0 0 0)");
}

TEST(DictionaryParser, ReadsOpenFoamWordsAndNumbers) {
    const Dictionary d =
        Dictionary::readString("a latestTime; b p_rgh; c Gauss<linear>; d 1; e -2.5; f 1e-5; g .5; h +3;"
                               " i 1.2.3; j -; k inf;");
    for (const char* word : {"a", "b", "c", "i", "j", "k"})
        EXPECT_EQ(d.entry(word).tokens.front().kind, Token::Kind::word) << word;
    EXPECT_EQ(d.get<std::string>("c"), "Gauss<linear>");
    EXPECT_DOUBLE_EQ(d.get<double>("d"), 1);
    EXPECT_DOUBLE_EQ(d.get<double>("e"), -2.5);
    EXPECT_DOUBLE_EQ(d.get<double>("f"), 1e-5);
    EXPECT_DOUBLE_EQ(d.get<double>("g"), 0.5);
    EXPECT_DOUBLE_EQ(d.get<double>("h"), 3);
    EXPECT_EQ(d.entry("f").tokens.front().text, "1e-5"); // numbers keep their spelling
}

TEST(DictionaryParser, ReadsNestedSubDictionaries) {
    const Dictionary d = Dictionary::readString("fluid\n{\n    type box;\n    inner { depth 3; }\n}\nafter 1;\n",
                                                "system/pointCloudDict");
    ASSERT_TRUE(d.isDict("fluid"));
    const Dictionary& fluid = d.subDict("fluid");
    EXPECT_EQ(fluid.name(), "system/pointCloudDict/fluid");
    EXPECT_EQ(fluid.where().line, 2); // the opening brace
    EXPECT_EQ(fluid.get<std::string>("type"), "box");
    EXPECT_EQ(fluid.subDict("inner").name(), "system/pointCloudDict/fluid/inner");
    EXPECT_EQ(fluid.subDict("inner").get<int>("depth"), 3);
    EXPECT_EQ(d.get<int>("after"), 1);
}

TEST(DictionaryParser, ReadsListsOfNumbersVectorsAndWords) {
    const Dictionary d = Dictionary::readString("s (1 2.5 -3);\nv ((0 0 0) (1 2 3));\nw (left right top);\ne ();\n");
    EXPECT_EQ(d.get<std::vector<double>>("s"), (std::vector<double>{1, 2.5, -3}));
    const auto v = d.get<std::vector<Eigen::VectorXd>>("v");
    ASSERT_EQ(v.size(), 2u);
    EXPECT_EQ(v[1], Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(d.get<std::vector<std::string>>("w"), (std::vector<std::string>{"left", "right", "top"}));
    EXPECT_TRUE(d.get<std::vector<double>>("e").empty());
}

TEST(DictionaryParser, ReadsNestedLists) {
    const Dictionary d = Dictionary::readString("n (1 (2 (3 4)) word \"q s\");");
    const Token& list = d.entry("n").tokens.front();
    ASSERT_EQ(list.items.size(), 4u);
    EXPECT_EQ(list.items[1].items[1].items[1].number, 4);
    EXPECT_EQ(list.items[3].kind, Token::Kind::string);
    EXPECT_EQ(list.str(), "(1 (2 (3 4)) word \"q s\")");
}

TEST(DictionaryParser, ReadsNestedListsOfDictionaries) {
    const Dictionary d = Dictionary::readString(
        "zones\n(\n    { type sphere; radius 1; }\n    { type box; min (0 0); max (1 1); }\n);\n", "dict");
    const auto zones = d.dictList("zones");
    ASSERT_EQ(zones.size(), 2u);
    EXPECT_EQ(zones[0]->get<double>("radius"), 1);
    EXPECT_EQ(zones[1]->getVector("max", 2), Eigen::Vector2d(1, 1));
    EXPECT_EQ(zones[1]->name(), "dict/zones[1]");
    EXPECT_EQ(zones[1]->where().line, 4);
    EXPECT_TRUE(Dictionary::readString("zones ();").dictList("zones").empty());
}

TEST(DictionaryParser, ReadsQuotedStrings) {
    const Dictionary d = Dictionary::readString("title \"dam break; 2D {case}\";\nescaped \"say \\\"hi\\\"\";\n");
    EXPECT_EQ(d.get<std::string>("title"), "dam break; 2D {case}");
    EXPECT_EQ(d.get<std::string>("escaped"), "say \"hi\"");
    EXPECT_EQ(d.entry("title").tokens.front().kind, Token::Kind::string);
}

TEST(DictionaryParser, SkipsLineComments) {
    const Dictionary d = Dictionary::readString("// header\na 1; // trailing ; { (\n// b 2;\nc 3;\n");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"a", "c"}));
    EXPECT_EQ(d.whereOf("c").line, 4);
}

TEST(DictionaryParser, SkipsBlockCommentsAndCountsTheirLines) {
    const Dictionary d = Dictionary::readString("/* a\n b 2;\n*/ a 1;\nc/* inline */3;\n");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"a", "c"}));
    EXPECT_EQ(d.whereOf("a").line, 3);
    EXPECT_EQ(d.get<int>("c"), 3);
}

TEST(DictionaryParser, DropsTheFoamFileHeader) {
    const Dictionary d = Dictionary::readString("FoamFile\n{\n    version 2.0;\n    format ascii;\n    class "
                                                "dictionary;\n    object pointCloudDict;\n}\nh 0.01;\n");
    EXPECT_FALSE(d.has("FoamFile"));
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"h"}));
    EXPECT_EQ(d.whereOf("h").line, 8);
}

TEST(DictionaryParser, DropsTheFoamFileHeaderOfAnIncludedFile) {
    TempDir dir;
    dir.write("system/part", "FoamFile { version 2.0; object part; }\nx 1;\n");
    const auto file = dir.write("system/main", "sub\n{\n    #include \"part\"\n}\n");
    EXPECT_EQ(Dictionary::readFile(file).subDict("sub").keys(), (std::vector<std::string>{"x"}));
}

TEST(DictionaryParser, ReplacesARepeatedKeyInPlace) {
    const Dictionary d = Dictionary::readString("a 1; b 2; a 3;");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(d.get<int>("a"), 3);
}

// Issue 28's probe: `endTime` or `h` twice was accepted silently. The last one is used (OpenFOAM does so, and
// scripts override a key by appending it), with a warning naming the file, both lines and the key.
TEST(DictionaryParser, WarnsOfAKeyGivenTwiceInOneDictionaryNamingBothLines) {
    testing::internal::CaptureStderr();
    const Dictionary d = Dictionary::readString("endTime 1;\nfluid\n{\n    h 0.1;\n    h 0.2;\n}\nendTime 2;\n",
                                                "system/controlDict");
    const std::string warnings = testing::internal::GetCapturedStderr();
    EXPECT_EQ(d.get<int>("endTime"), 2);
    EXPECT_DOUBLE_EQ(d.subDict("fluid").get<double>("h"), 0.2);
    EXPECT_TRUE(contains(warnings, "WARNING: system/controlDict:7: keyword 'endTime' is given twice in "
                                   "system/controlDict (lines 1 and 7): the last one, line 7, is used"))
        << warnings;
    EXPECT_TRUE(contains(warnings, "system/controlDict:5: keyword 'h' is given twice in system/controlDict/fluid "
                                   "(lines 4 and 5)"))
        << warnings;
}

// `$defaults;` then a key of its own, or an #include then a key of the including file: the override idiom,
// silent. Keys of one name in different dictionaries are no duplicates either.
TEST(DictionaryParser, OverridingAMergedOrIncludedKeyIsSilent) {
    TempDir dir;
    dir.write("defaults", "h 0.1;\n");
    const auto file = dir.write("dict", "base { h 1; n 2; }\nzone { $base; h 3; }\n#include \"defaults\"\nh 0.2;\n"
                                        "other { h 1; }\n");
    testing::internal::CaptureStderr();
    const Dictionary d = Dictionary::readFile(file);
    const std::string warnings = testing::internal::GetCapturedStderr();
    EXPECT_EQ(warnings, "");
    EXPECT_EQ(d.subDict("zone").get<int>("h"), 3);
    EXPECT_DOUBLE_EQ(d.get<double>("h"), 0.2);
}

// A UTF-8 byte-order mark (some Windows editors write one) was read as part of the first keyword: skipped at
// the start of a file, as most tools do; anywhere else it is part of a word (which the declared-keys check
// rejects as an unknown keyword).
TEST(DictionaryParser, SkipsAByteOrderMarkAtTheStartOfAFile) {
    TempDir dir;
    dir.write("inc", "\xEF\xBB\xBF" "b 2;\n");
    const auto file = dir.write("dict", "\xEF\xBB\xBF" "FoamFile { version 2.0; }\na 1;\n#include \"inc\"\n");
    const Dictionary d = Dictionary::readFile(file);
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(d.whereOf("a").line, 2);
    EXPECT_FALSE(Dictionary::readString("a 1;\n\xEF\xBB\xBF" "b 2;\n").has("b"));
}

// A NUL byte was read into garbage keywords: an error naming the file and the line.
TEST(DictionaryParser, NulByteIsAnErrorNamingTheFileAndLine) {
    TempDir dir;
    const auto file = dir.write("dict", std::string("a 1;\nb 2;\nc 3\0;\n", 16));
    const std::string message = inputError([&] { Dictionary::readFile(file); });
    EXPECT_TRUE(contains(message, file.lexically_normal().string() + ":3: a NUL byte")) << message;
    dir.write("inc", std::string("\0", 1));
    const auto including = dir.write("main", "x 1;\n#include \"inc\"\n");
    EXPECT_TRUE(contains(inputError([&] { Dictionary::readFile(including); }), "inc:1: a NUL byte"));
}

TEST(DictionaryParser, SubstitutesAnEarlierKey) {
    const Dictionary d =
        Dictionary::readString("h 0.01;\nhFine $h;\nlist ($h 2 $h);\nmulti uniform 3;\ncopy $multi;\n");
    EXPECT_DOUBLE_EQ(d.get<double>("hFine"), 0.01);
    EXPECT_EQ(d.get<std::vector<double>>("list"), (std::vector<double>{0.01, 2, 0.01}));
    EXPECT_EQ(d.entry("copy").tokens.size(), 2u); // several tokens
    EXPECT_EQ(d.entry("copy").tokens[1].number, 3);
}

TEST(DictionaryParser, SubstitutesFromEnclosingScopes) {
    const Dictionary d = Dictionary::readString("h 2;\nouter { h 3; inner { a $h; } b $h; }\nc $h;\n");
    EXPECT_EQ(d.subDict("outer").subDict("inner").get<int>("a"), 3); // nearest scope first
    EXPECT_EQ(d.subDict("outer").get<int>("b"), 3);
    EXPECT_EQ(d.get<int>("c"), 2);
}

TEST(DictionaryParser, SubstitutesAScopedKeyWithSlash) {
    const Dictionary d =
        Dictionary::readString("fluid { max (1 2); deep { x 5; } }\nwidth $fluid/max;\nx $fluid/deep/x;\n");
    EXPECT_EQ(d.getVector("width", 2), Eigen::Vector2d(1, 2));
    EXPECT_EQ(d.get<int>("x"), 5);
}

TEST(DictionaryParser, SubstitutesAScopedKeyWithDot) {
    const Dictionary d = Dictionary::readString("fluid { max (1 2); }\nwidth $fluid.max;\nbraced ${fluid.max};\n");
    EXPECT_EQ(d.getVector("width", 2), Eigen::Vector2d(1, 2));
    EXPECT_EQ(d.getVector("braced", 2), Eigen::Vector2d(1, 2));
}

TEST(DictionaryParser, SubstitutesAWholeSubDictionary) {
    const Dictionary d =
        Dictionary::readString("base { type box; size 2; }\ncopy $base;\nmerged { $base; size 3; }\n", "dict");
    ASSERT_TRUE(d.isDict("copy"));
    EXPECT_EQ(d.subDict("copy").name(), "dict/copy");
    EXPECT_EQ(d.subDict("copy").get<int>("size"), 2);
    EXPECT_EQ(d.subDict("merged").get<std::string>("type"), "box");
    EXPECT_EQ(d.subDict("merged").get<int>("size"), 3);
    EXPECT_EQ(d.subDict("base").get<int>("size"), 2); // the source is not changed
}

TEST(DictionaryParser, IncludesAFileRelativeToTheIncludingFile) {
    TempDir dir;
    dir.write("case/system/geometryDict", "radius 0.5;\nshared { a 1; }\n");
    const auto file = dir.write("case/system/pointCloudDict", "h 1;\n#include \"geometryDict\"\nr $radius;\n");
    const Dictionary d = Dictionary::readFile(file);
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"h", "radius", "shared", "r"}));
    EXPECT_DOUBLE_EQ(d.get<double>("r"), 0.5);
    EXPECT_TRUE(contains(d.whereOf("radius").file, "geometryDict"));
    EXPECT_EQ(d.whereOf("radius").line, 1);
    EXPECT_EQ(d.whereOf("r").line, 3);
}

TEST(DictionaryParser, IncludesIntoTheCurrentSubDictionary) {
    TempDir dir;
    dir.write("a/inc/part", "x 7;\n");
    const auto file = dir.write("a/main", "sub\n{\n    #include \"inc/part\"\n    y $x;\n}\n");
    const Dictionary d = Dictionary::readFile(file);
    EXPECT_EQ(d.subDict("sub").get<int>("x"), 7);
    EXPECT_EQ(d.subDict("sub").get<int>("y"), 7);
}

TEST(DictionaryParser, RecordsTheFileAndLineOfEveryToken) {
    const Dictionary d = Dictionary::readString("a\n(\n  1\n  2\n);\n", "f");
    const Token& list = d.entry("a").tokens.front();
    EXPECT_EQ(list.where.line, 2);
    EXPECT_EQ(list.items[1].where.line, 4);
    EXPECT_EQ(list.items[1].where.file, "f");
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(DictionaryParser, RejectsAMissingSemicolonBeforeAClosingBrace) {
    const std::string msg =
        inputError([] { Dictionary::readString("fluid\n{\n    a 1\n    b 2\n}\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:3: keyword 'a': expected ';'")) << msg;
    EXPECT_TRUE(contains(msg, "'}' at line 5")) << msg;
}

TEST(DictionaryParser, RejectsAMissingSemicolonAtTheEnd) {
    const std::string msg = inputError([] { Dictionary::readString("a 1;\nb 2\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:2: keyword 'b': expected ';' at the end of the entry, got end of file"))
        << msg;
}

TEST(DictionaryParser, RejectsAKeyFollowedByTheEnd) {
    const std::string msg = inputError([] { Dictionary::readString("a 1;\n\nlonely\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:3: keyword 'lonely': expected ';'")) << msg;
}

TEST(DictionaryParser, RejectsAnUnclosedBraceAtItsLine) {
    const std::string msg = inputError([] { Dictionary::readString("a 1;\nfluid\n{\n    b 2;\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(
        msg, "pointCloudDict:3: keyword 'fluid': expected '}' to close the dictionary opened here, got end of file"))
        << msg;
}

TEST(DictionaryParser, RejectsAnUnexpectedClosingBrace) {
    const std::string msg = inputError([] { Dictionary::readString("a 1;\n}\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:2: unexpected '}'")) << msg;
}

TEST(DictionaryParser, RejectsAnUnclosedParenthesisAtItsLine) {
    const std::string msg =
        inputError([] { Dictionary::readString("a 1;\norigin (0 0\n   0;\nb 2;\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(
        msg, "pointCloudDict:2: keyword 'origin': expected ')' to close the list opened here, got ';' at line 3"))
        << msg;
    const std::string eof = inputError([] { Dictionary::readString("\nlist ((1 2) (3\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(eof, "pointCloudDict:2: keyword 'list': expected ')'")) << eof;
}

TEST(DictionaryParser, RejectsAnUnexpectedClosingParenthesis) {
    const std::string msg = inputError([] { Dictionary::readString("a 1;\norigin (0 0 0));\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:2: keyword 'origin'")) << msg;
    EXPECT_TRUE(contains(msg, "unexpected ')'")) << msg;
}

TEST(DictionaryParser, RejectsAnUnterminatedBlockComment) {
    const std::string msg = inputError([] { Dictionary::readString("a 1;\n/* open\nb 2;\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:2: unterminated comment")) << msg;
}

TEST(DictionaryParser, RejectsAnUnterminatedString) {
    const std::string msg = inputError([] { Dictionary::readString("a 1;\ntitle \"open;\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:2: unterminated string")) << msg;
}

TEST(DictionaryParser, RejectsAMissingFile) {
    const std::string msg = inputError([] { Dictionary::readFile("no/such/pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "no/such/pointCloudDict")) << msg;
    EXPECT_TRUE(contains(msg, "cannot open")) << msg;
}

TEST(DictionaryParser, RejectsAMissingIncludeFileAtTheIncludeLine) {
    TempDir dir;
    const auto file = dir.write("system/pointCloudDict", "h 1;\n\n#include \"geometryDict\"\n");
    const std::string msg = inputError([&] { Dictionary::readFile(file); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:3: #include \"geometryDict\": cannot open the file")) << msg;
    EXPECT_TRUE(contains(msg, "system/geometryDict")) << msg;
}

TEST(DictionaryParser, RejectsARecursiveIncludeNamingTheChain) {
    TempDir dir;
    dir.write("system/a", "x 1;\n#include \"b\"\n");
    dir.write("system/b", "y 1;\n\n#include \"a\"\n");
    const std::string msg = inputError([&] { Dictionary::readFile(dir.path() / "system/a"); });
    EXPECT_TRUE(contains(msg, "system/b:3: recursive #include \"a\"")) << msg;
    EXPECT_TRUE(contains(msg, "system/a -> ")) << msg;
    EXPECT_TRUE(contains(msg, "system/b -> ")) << msg;

    const auto self = dir.write("system/self", "#include \"self\"\n");
    const std::string own = inputError([&] { Dictionary::readFile(self); });
    EXPECT_TRUE(contains(own, "self:1: recursive #include \"self\"")) << own;
}

TEST(DictionaryParser, RejectsAnUndefinedSubstitution) {
    const std::string msg = inputError([] { Dictionary::readString("h 1;\n\nhFine $hh;\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:3: keyword 'hFine'")) << msg;
    EXPECT_TRUE(contains(msg, "undefined '$hh'; did you mean '$h'?")) << msg;
}

TEST(DictionaryParser, RejectsASubstitutionOfALaterKey) {
    const std::string msg = inputError([] { Dictionary::readString("a $b;\nb 1;\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:1: keyword 'a'")) << msg;
    EXPECT_TRUE(contains(msg, "undefined '$b'")) << msg;
}

TEST(DictionaryParser, RejectsAnUndefinedScopedSubstitution) {
    const std::string msg =
        inputError([] { Dictionary::readString("fluid { max 1; }\nw ($fluid/min);\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:2: keyword 'w'")) << msg;
    EXPECT_TRUE(contains(msg, "'$fluid/min'")) << msg;
}

TEST(DictionaryParser, RejectsAnUnknownDirective) {
    const std::string msg = inputError([] { Dictionary::readString("\n#includeEtc \"x\"\n", "pointCloudDict"); });
    EXPECT_TRUE(contains(msg, "pointCloudDict:2: unknown directive '#includeEtc'")) << msg;
}

namespace {

// `a { a { ... 1; } }` n levels deep, and the list `a ((((...))));` likewise.
std::string nestedDictionaries(int n) {
    std::string text;
    for (int k = 0; k < n - 1; ++k) text += "a {\n";
    text += "a 1;\n";
    for (int k = 0; k < n - 1; ++k) text += "}\n";
    return text;
}
std::string nestedLists(int n) {
    return "a " + std::string(static_cast<std::size_t>(n), '(') + "1" + std::string(static_cast<std::size_t>(n), ')') + ";";
}

} // namespace

// Issue 28's probe: 10 000 levels crashed the parser (the stack); now a clear error at the level that is too deep.
TEST(DictionaryParser, NestingDeeperThanAHundredLevelsIsAnError) {
    EXPECT_NO_THROW(Dictionary::readString(nestedDictionaries(101), "deep"));  // 100 sub-dictionaries
    EXPECT_NO_THROW(Dictionary::readString(nestedLists(100), "deep"));
    std::string m = inputError([] { Dictionary::readString(nestedDictionaries(10000), "deep"); });
    EXPECT_NE(m.find("deep:101: keyword 'a': expected dictionaries and lists nested at most 100 levels deep, got a deeper one"),
              std::string::npos)
        << m;
    m = inputError([] { Dictionary::readString(nestedLists(20000), "deep"); });
    EXPECT_NE(m.find("deep:1: keyword 'a': expected dictionaries and lists nested at most 100 levels deep"), std::string::npos) << m;
    m = inputError([] { Dictionary::readString("a ( " + nestedDictionaries(101) + " );", "deep"); });
    EXPECT_NE(m.find("nested at most 100 levels deep"), std::string::npos) << m;
}
