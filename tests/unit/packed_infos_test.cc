#include "wire/packed_infos.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "wire/convert.h"

namespace gymrpc::wire {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

// What a server sends for `infos` when its client asks for packed infos.
struct Packed {
  PackedInfoList packed;
  StructList per_copy;
};

Packed Pack(const std::vector<Struct>& infos) {
  Packed out;
  PackInfos(infos, &out.packed, &out.per_copy);
  return out;
}

const v1::PackedInfo* Find(const Packed& packed, const std::string& key) {
  for (const v1::PackedInfo& info : packed.packed) {
    if (info.key() == key) return &info;
  }
  return nullptr;
}

std::vector<std::string> PackedKeys(const Packed& packed) {
  std::vector<std::string> keys;
  for (const v1::PackedInfo& info : packed.packed) keys.push_back(info.key());
  return keys;
}

std::vector<int64_t> Shape(const v1::PackedInfo& info) {
  return {info.values().shape().begin(), info.values().shape().end()};
}

// The infos back after a trip through the bytes of a real answer.
std::vector<Struct> OverTheWire(const std::vector<Struct>& infos) {
  v1::VectorStepResponse sent;
  PackInfos(infos, sent.mutable_packed_infos(), sent.mutable_infos());
  v1::VectorStepResponse received;
  EXPECT_TRUE(received.ParseFromString(sent.SerializeAsString()));
  absl::StatusOr<std::vector<Struct>> back =
      UnpackInfos(received.packed_infos(), received.infos(), static_cast<int>(infos.size()));
  EXPECT_TRUE(back.ok()) << back.status();
  return back.ok() ? *back : std::vector<Struct>{};
}

TEST(PackedInfosTest, NumbersBoolsAndListsPackOneTensorPerKey) {
  const std::vector<Struct> infos = {
      {{"prob", 1.0},
       {"action_mask", List{1, 0, 1}},
       {"done", true},
       {"x", 0.5},
       {"grid", List{List{1, 2, 3}, List{4, 5, 6}}}},
      {{"prob", 0.0},
       {"action_mask", List{0, 1, 1}},
       {"done", false},
       {"x", -2.25},
       {"grid", List{List{7, 8, 9}, List{10, 11, 12}}}},
  };
  const Packed packed = Pack(infos);
  EXPECT_THAT(PackedKeys(packed), ElementsAre("action_mask", "done", "grid", "prob", "x"));
  EXPECT_EQ(packed.per_copy.size(), 0);

  const v1::PackedInfo& mask = *Find(packed, "action_mask");
  EXPECT_EQ(mask.values().dtype(), v1::DTYPE_INT64);
  EXPECT_THAT(Shape(mask), ElementsAre(2, 3));
  EXPECT_THAT(mask.values().int64_values(), ElementsAre(1, 0, 1, 0, 1, 1));
  EXPECT_THAT(mask.present_flags(), IsEmpty());  // every copy has it

  const v1::PackedInfo& done = *Find(packed, "done");
  EXPECT_EQ(done.values().dtype(), v1::DTYPE_BOOL);
  EXPECT_THAT(Shape(done), ElementsAre(2));
  EXPECT_THAT(done.values().bool_values(), ElementsAre(true, false));

  const v1::PackedInfo& grid = *Find(packed, "grid");
  EXPECT_EQ(grid.values().dtype(), v1::DTYPE_INT64);
  EXPECT_THAT(Shape(grid), ElementsAre(2, 2, 3));
  EXPECT_THAT(grid.values().int64_values(), ElementsAre(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12));

  EXPECT_EQ(Find(packed, "prob")->values().dtype(), v1::DTYPE_INT64);
  const v1::PackedInfo& x = *Find(packed, "x");
  EXPECT_EQ(x.values().dtype(), v1::DTYPE_FLOAT64);
  EXPECT_THAT(x.values().float64_values(), ElementsAre(0.5, -2.25));
}

TEST(PackedInfosTest, CopiesWithoutAKeyAreMaskedOutAndZeroFilled) {
  const std::vector<Struct> infos = {
      {{"prob", 0.25}, {"flag", true}},
      {},
      {{"prob", 0.5}, {"mask", List{1, 1}}},
  };
  const Packed packed = Pack(infos);
  const v1::PackedInfo& prob = *Find(packed, "prob");
  EXPECT_THAT(prob.values().float64_values(), ElementsAre(0.25, 0.0, 0.5));
  EXPECT_THAT(prob.present_flags(), ElementsAre(true, false, true));
  const v1::PackedInfo& flag = *Find(packed, "flag");
  EXPECT_THAT(flag.values().bool_values(), ElementsAre(true, false, false));
  EXPECT_THAT(flag.present_flags(), ElementsAre(true, false, false));
  const v1::PackedInfo& mask = *Find(packed, "mask");
  EXPECT_THAT(Shape(mask), ElementsAre(3, 2));
  EXPECT_THAT(mask.values().int64_values(), ElementsAre(0, 0, 0, 0, 1, 1));
  EXPECT_THAT(mask.present_flags(), ElementsAre(false, false, true));
  EXPECT_EQ(OverTheWire(infos), infos);
}

TEST(PackedInfosTest, NumbersTravelAsInt64OnlyWhenTheyComeBackTheSame) {
  constexpr double kTwoToThe53 = 9007199254740992.0;
  const auto dtype_of = [](Value a, Value b) {
    const Packed packed = Pack({{{"k", a}}, {{"k", b}}});
    return Find(packed, "k")->values().dtype();
  };
  EXPECT_EQ(dtype_of(3.0, -7.0), v1::DTYPE_INT64);
  EXPECT_EQ(dtype_of(kTwoToThe53, -kTwoToThe53), v1::DTYPE_INT64);
  EXPECT_EQ(dtype_of(1.0, 0.5), v1::DTYPE_FLOAT64);
  EXPECT_EQ(dtype_of(1.0, -0.0), v1::DTYPE_FLOAT64);
  EXPECT_EQ(dtype_of(1.0, kTwoToThe53 + 2), v1::DTYPE_FLOAT64);
  EXPECT_EQ(dtype_of(1.0, std::numeric_limits<double>::infinity()), v1::DTYPE_FLOAT64);
  EXPECT_EQ(dtype_of(1.0, std::numeric_limits<double>::quiet_NaN()), v1::DTYPE_FLOAT64);
  EXPECT_EQ(dtype_of(List{1, 2}, List{3, 4.5}), v1::DTYPE_FLOAT64);

  // The numbers an int64 could not carry come back bit for bit.
  const std::vector<Struct> odd = {
      {{"k", -0.0}},
      {{"k", std::numeric_limits<double>::quiet_NaN()}},
      {{"k", kTwoToThe53 + 2}},
      {{"k", 1e-310}},  // subnormal
  };
  const std::vector<Struct> back = OverTheWire(odd);
  ASSERT_EQ(back.size(), odd.size());
  EXPECT_TRUE(std::signbit(back[0].at("k").number_value()));
  EXPECT_EQ(back[0].at("k").number_value(), 0.0);
  EXPECT_TRUE(std::isnan(back[1].at("k").number_value()));
  EXPECT_EQ(back[2], odd[2]);
  EXPECT_EQ(back[3], odd[3]);
}

TEST(PackedInfosTest, WhatDoesNotPackStaysInItsCopysStructUnderItsKey) {
  const Struct final_info = {{"prob", 1.0}, {"action_mask", List{1, 0}}};
  const std::vector<Struct> infos = {
      {{"prob", 1.0},
       {"name", "a"},
       {"nothing", Value()},
       {"final_info", final_info},
       {"ragged", List{List{1, 2}, List{3}}},
       {"mixed", List{1, true}},
       {"words", List{"a", "b"}},
       {"empty_inside", List{Value(List{})}},
       {"number_or_list", 1.0},
       {"bool_or_number", true},
       {"lengths", List{1, 2}}},
      {{"prob", 0.5},
       {"number_or_list", List{1.0}},
       {"bool_or_number", 1.0},
       {"lengths", List{1, 2, 3}}},
  };
  const Packed packed = Pack(infos);
  EXPECT_THAT(PackedKeys(packed), ElementsAre("prob"));
  ASSERT_EQ(packed.per_copy.size(), 2);
  std::vector<std::string> first_keys;
  for (const auto& [key, value] : packed.per_copy[0].fields()) first_keys.push_back(key);
  std::sort(first_keys.begin(), first_keys.end());
  EXPECT_THAT(first_keys,
              ElementsAre("bool_or_number", "empty_inside", "final_info", "lengths", "mixed",
                          "name", "nothing", "number_or_list", "ragged", "words"));
  EXPECT_EQ(packed.per_copy[1].fields_size(), 3);
  EXPECT_EQ(packed.per_copy[1].fields().count("prob"), 0);
  EXPECT_EQ(StructFromProto(packed.per_copy[0]).at("final_info"), Value(final_info));
  EXPECT_EQ(OverTheWire(infos), infos);
}

TEST(PackedInfosTest, SameStepAutoresetInfosRoundTripExactly) {
  // Taxi's infos with same-step autoreset, copy 1 at the end of an episode.
  const Struct step_info = {{"prob", 1.0}, {"action_mask", List{1, 1, 0, 1, 0, 0}}};
  std::vector<Struct> infos(4, step_info);
  infos[1]["final_obs"] = 328.0;
  infos[1]["final_info"] = step_info;
  const Packed packed = Pack(infos);
  EXPECT_THAT(PackedKeys(packed), ElementsAre("action_mask", "final_obs", "prob"));
  EXPECT_THAT(Find(packed, "final_obs")->present_flags(), ElementsAre(false, true, false, false));
  ASSERT_EQ(packed.per_copy.size(), 4);
  EXPECT_EQ(packed.per_copy[0].fields_size(), 0);
  EXPECT_EQ(packed.per_copy[1].fields_size(), 1);
  EXPECT_EQ(OverTheWire(infos), infos);
}

TEST(PackedInfosTest, EveryKindOfValueRoundTrips) {
  const std::vector<Struct> infos = {
      {{"f", 0.1},
       {"i", -3.0},
       {"b", false},
       {"empty", List{}},
       {"cube", List{List{Value(List{true, false})}, List{Value(List{false, false})}}},
       {"force", List{1.5, -1e300}},
       {"s", "text"},
       {"nested", Struct{{"deep", Struct{{"x", List{1, "y"}}}}}}},
      {{"f", 1e-9},
       {"i", 42.0},
       {"b", true},
       {"empty", List{}},
       {"cube", List{List{Value(List{true, true})}, List{Value(List{true, false})}}},
       {"force", List{0.0, 2.0}}},
      {},
  };
  EXPECT_EQ(OverTheWire(infos), infos);
  EXPECT_EQ(OverTheWire(std::vector<Struct>(2)), std::vector<Struct>(2));
  const Packed nothing = Pack(std::vector<Struct>(3));
  EXPECT_EQ(nothing.packed.size(), 0);
  EXPECT_EQ(nothing.per_copy.size(), 0);
}

TEST(PackedInfosTest, AnswersWithEveryKeyPerCopyAreReadAsTheyAre) {
  // What a server that does not pack (or a client that did not ask) sends.
  const std::vector<Struct> infos = {{{"prob", 1.0}, {"action_mask", List{1, 0}}}, {}};
  StructList per_copy;
  for (const Struct& info : infos) StructToProto(info, per_copy.Add());
  absl::StatusOr<std::vector<Struct>> back = UnpackInfos({}, per_copy, 2);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, infos);
}

TEST(PackedInfosTest, MalformedAnswersAreRefusedWithAReason) {
  const std::vector<Struct> infos = {{{"prob", 1.0}}, {{"prob", 0.5}}};
  const auto refusal = [](const Packed& answer, int num_envs) {
    absl::Status status = UnpackInfos(answer.packed, answer.per_copy, num_envs).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
    return std::string(status.message());
  };
  EXPECT_THAT(refusal(Pack(infos), 3), HasSubstr("shape (2,), not (3, ...)"));

  Packed per_copy_count = Pack(infos);
  per_copy_count.per_copy.Add();
  EXPECT_THAT(refusal(per_copy_count, 2), HasSubstr("1 info Structs for 2 copies"));

  Packed both = Pack(infos);
  StructToProto({{"prob", 2.0}}, both.per_copy.Add());
  both.per_copy.Add();
  EXPECT_THAT(refusal(both, 2), HasSubstr("gives copy 0 a key it has already"));

  Packed twice = Pack(infos);
  *twice.packed.Add() = twice.packed[0];
  EXPECT_THAT(refusal(twice, 2), HasSubstr("gives copy 0 a key it has already"));

  Packed mask = Pack(infos);
  mask.packed[0].add_present_flags(true);
  EXPECT_THAT(refusal(mask, 2), HasSubstr("marks 1 copies, not 2"));

  Packed float32 = Pack(infos);
  v1::Tensor* values = float32.packed[0].mutable_values();
  values->clear_float64_values();
  values->set_dtype(v1::DTYPE_FLOAT32);
  values->add_float32_values(1.0f);
  values->add_float32_values(0.5f);
  EXPECT_THAT(refusal(float32, 2), HasSubstr("is float32; packed infos are bool, int64 or"));

  Packed count = Pack(infos);
  count.packed[0].mutable_values()->add_float64_values(1.0);
  EXPECT_THAT(refusal(count, 2), HasSubstr("carries 3 values"));

  Packed empty_lists = Pack(infos);
  values = empty_lists.packed[0].mutable_values();
  values->clear_float64_values();
  values->add_shape(1 << 20);
  values->add_shape(0);
  EXPECT_THAT(refusal(empty_lists, 2), HasSubstr("not a shape of packed lists"));

  Packed deep = Pack(infos);
  for (int d = 0; d < 40; ++d) deep.packed[0].mutable_values()->add_shape(1);
  EXPECT_THAT(refusal(deep, 2), HasSubstr("not a shape of packed lists"));
}

}  // namespace
}  // namespace gymrpc::wire
