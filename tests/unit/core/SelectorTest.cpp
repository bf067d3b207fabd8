// SPDX-License-Identifier: GPL-3.0-or-later
// Selector: run-time selection by `type`, with a tiny family of animals.
#include "TestSupport.hpp"

#include "core/Log.hpp"
#include "core/Selector.hpp"

using namespace conflux;
using conflux::test::contains;
using conflux::test::inputError;

namespace {

class Animal {
public:
    virtual ~Animal() = default;
    virtual std::string speak() const = 0;
};

class Cat : public Animal {
public:
    explicit Cat(int lives) : lives_(lives) {}
    std::string speak() const override { return "meow x" + std::to_string(lives_); }

private:
    int lives_;
};

class Dog : public Animal {
public:
    Dog(std::string name, std::string owner) : name_(std::move(name)), owner_(std::move(owner)) {}
    std::string speak() const override { return name_ + " of " + owner_ + ": woof"; }

private:
    std::string name_, owner_;
};

// The family's table, as a library would own it: a function-local static. The factory gets one
// extra argument (the owner) to show Selector's Args.
const Selector<Animal, const std::string&>& animals() {
    static const Selector<Animal, const std::string&> table = [] {
        Selector<Animal, const std::string&> t("animal", "pets that speak");
        Keys cat("cat", "a cat");
        cat.integer("lives", "lives left").defaultValue("9").min(1).max(9);
        t.add("cat", cat, [](const Dictionary& d, const CheckContext&, const std::string&) {
            return std::make_unique<Cat>(d.get<int>("lives"));
        });
        Keys dog("dog", "a dog");
        dog.word("name", "its name").required();
        t.add("dog", dog, [](const Dictionary& d, const CheckContext&, const std::string& owner) {
            return std::make_unique<Dog>(d.get<std::string>("name"), owner);
        });
        return t;
    }();
    return table;
}

struct SelectorTest : ::testing::Test {
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};
using Selector_ = SelectorTest;

} // namespace

TEST_F(Selector_, CreatesTheSelectedTypeWithCheckedKeys) {
    const auto cat = animals().create(Dictionary::readString("type cat;", "pets"), {}, "Ann");
    EXPECT_EQ(cat->speak(), "meow x9"); // the default was filled in before the factory ran
    const auto dog = animals().create(Dictionary::readString("type dog; name Rex;", "pets"), {}, "Ann");
    EXPECT_EQ(dog->speak(), "Rex of Ann: woof");
}

TEST_F(Selector_, RejectsAnUnknownTypeListingTheValidNames) {
    const std::string msg =
        inputError([] { animals().create(Dictionary::readString("\ntype cow;\n", "system/pets"), {}, "Ann"); });
    EXPECT_TRUE(contains(
        msg, "system/pets:2: keyword 'type': expected an animal type, one of: cat dog, got unknown type 'cow'"))
        << msg;
}

TEST_F(Selector_, ChecksTheKeysOfTheSelectedType) {
    const std::string unknown =
        inputError([] { animals().create(Dictionary::readString("type cat;\nlifes 3;\n", "system/pets"), {}, ""); });
    EXPECT_TRUE(contains(unknown, "system/pets:2: keyword 'lifes'")) << unknown;
    EXPECT_TRUE(contains(unknown, "did you mean 'lives'?")) << unknown;
    const std::string range =
        inputError([] { animals().create(Dictionary::readString("type cat;\nlives 10;\n", "system/pets"), {}, ""); });
    EXPECT_TRUE(contains(range, "system/pets:2: keyword 'lives': expected an integer in [1, 9], got '10'")) << range;
    const std::string missing =
        inputError([] { animals().create(Dictionary::readString("type dog;", "system/pets"), {}, ""); });
    EXPECT_TRUE(contains(missing, "system/pets: keyword 'name': expected a word (required")) << missing;
}
