// Convenience header for graintrace::contact: kinematics, laws, the models and their registry.
#pragma once
#include <graintrace/contact/kinematics.hpp>
#include <graintrace/contact/law.hpp>
#include <graintrace/contact/registry.hpp>
