#pragma once
// The basic uTasks every robot has, usable under any category (PS_uTaskSleep, base_uTaskSleep ...):
//   Sleep        sleepTime [s] (Double): non-busy wait; pause freezes the remaining time.
//   Template     varName1 (String), varName2 (Integer), varName3 (Double) -> retName1 (Integer) =
//                varName2: the thesis' PS_uTaskTemplate (Appendix B), does nothing but pass values.
//   SetVariable  value (any) -> result = value: give a plan variable a value or copy one.
//   Compare      a, b (any), op (String: == != < <= > >=, or eq ne lt le gt ge) -> result (Integer
//                1/0), numeric when both read as numbers (Integers compared exactly, not as doubles),
//                else text; feeds an IF.
//   Counter      value (Integer), step (Integer, default 1) -> result = value + step; loop counters.
#include "actionpool/hal/utask.hpp"

namespace actionpool::utasks {

void register_basic_utasks(hal::UTaskRegistry& registry);

}  // namespace actionpool::utasks
