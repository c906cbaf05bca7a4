#pragma once
/// \file
/// \brief The errors every isu function throws.
///
/// - isu::InputError: bad input (a malformed file, an unknown key, a missing, negative or
///   non-finite value, a wrong unit, a non-orthonormal orientation). Its message is one line that
///   names the field (with the file where there is one), the value and what is allowed;
///   InputError::field() gives the field alone. isu::MissingFileError, an InputError, is a file or
///   folder that does not exist.
/// - isu::GeometryError: a geometry the data cannot resolve: a singular orientation (gyrocompass
///   at a pole), an unobservable calibration plan (isu::UnobservableError), a solve that did not
///   converge (isu::NotConvergedError).
/// - isu::OutputError: an output that could not be written (a full disk, a closed pipe).
///
/// The command line maps them to exit statuses 2, 3 and 5; the Python module to isu.InputError,
/// isu.GeometryError (both ValueError), FileNotFoundError and OSError.
#include "models/input_error.h"
