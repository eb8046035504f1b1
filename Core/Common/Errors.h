// Typed exceptions thrown by the vtkCVT core.
//
// Every error names what is wrong with which input, so that a VTK filter can
// forward the message verbatim through vtkErrorMacro.
#ifndef CVT_COMMON_ERRORS_H
#define CVT_COMMON_ERRORS_H

#include <stdexcept>
#include <string>

namespace cvt
{

/// Base class of every exception the core throws.
class Error : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The domain (polygon, polyhedron, surface) is empty, degenerate or invalid.
class InvalidDomainError : public Error
{
public:
  using Error::Error;
};

/// Polygon loops cross themselves or each other, overlap along an edge or
/// touch an edge at a vertex; PolygonDomain::LoopReading::EvenOdd reads
/// them as the boundary of their even-odd region instead.
class IntersectingLoopsError : public InvalidDomainError
{
public:
  using InvalidDomainError::InvalidDomainError;
};

/// Sites are duplicated, outside the domain, non-finite or too many.
class InvalidSitesError : public Error
{
public:
  using Error::Error;
};

/// The density is not strictly positive and finite on the domain.
class InvalidDensityError : public Error
{
public:
  using Error::Error;
};

/// A parameter (iteration count, tolerance, memory size, ...) is out of range.
class InvalidArgumentError : public Error
{
public:
  using Error::Error;
};

/// A computation produced a non-finite value or lost consistency.
class NumericalError : public Error
{
public:
  using Error::Error;
};

} // namespace cvt

#endif
