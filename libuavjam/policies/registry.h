/**
 * @file registry.h
 * @brief The policies committed under libuavjam/policies/, by name.
 *
 * Not part of libuavjam itself (the library never holds weights): the build
 * generates build/<variant>/policies/registry.c from the headers in this folder
 * (tools/build/gen_registry.sh) and archives it as build/<variant>/libujpolicies.a.
 * The world simulator, the onboard LCM node and the tools use it to pick a
 * policy at run time; an autopilot includes the one header it flies instead.
 * A policy header `<name>.h` defines `uavjam_policy_<name>`.
 */
#ifndef UAVJAM_POLICIES_REGISTRY_H
#define UAVJAM_POLICIES_REGISTRY_H

#ifdef __cplusplus
extern "C" {
#endif

#include "uavjam/policy.h"

/** @return the model named `name` (the header's file name without .h), or NULL if none or name is NULL. */
const uavjam_model_t *uavjam_policy_find(const char *name);

/** @return the number of policies in the registry. */
uint32_t uavjam_policy_count(void);

/** @return the name of policy i (0 <= i < uavjam_policy_count()), or NULL past the end. */
const char *uavjam_policy_name_at(uint32_t i);

#ifdef __cplusplus
}
#endif

#endif /* UAVJAM_POLICIES_REGISTRY_H */
