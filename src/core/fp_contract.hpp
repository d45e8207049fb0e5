// SHT_FP_CONTRACT_OFF ... SHT_FP_CONTRACT_RESTORE: code between them is compiled without fused
// multiply-adds, for the loops that repeat OpenCV's float arithmetic operation for operation.
#pragma once

#if defined(__clang__)
#define SHT_FP_CONTRACT_OFF _Pragma("clang fp contract(off)")
#define SHT_FP_CONTRACT_RESTORE _Pragma("clang fp contract(on)")
#elif defined(__GNUC__)
#define SHT_FP_CONTRACT_OFF _Pragma("GCC push_options") _Pragma("GCC optimize(\"fp-contract=off\")")
#define SHT_FP_CONTRACT_RESTORE _Pragma("GCC pop_options")
#else
#define SHT_FP_CONTRACT_OFF
#define SHT_FP_CONTRACT_RESTORE
#endif
