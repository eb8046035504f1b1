#include "Density/Density.h"

#include "Common/Errors.h"

#include <cmath>
#include <sstream>

namespace cvt
{

Density::Density() = default;

Density Density::constant(double value)
{
  if (!std::isfinite(value) || value <= 0.0)
  {
    std::ostringstream msg;
    msg << "density must be finite and > 0, got the constant " << value;
    throw InvalidDensityError(msg.str());
  }
  Density d;
  d.TheKind = Kind::Constant;
  d.Value = value;
  return d;
}

Density Density::piecewiseLinear(std::vector<double> vertexValues)
{
  if (vertexValues.empty())
  {
    throw InvalidDensityError("piecewise-linear density has no vertex values");
  }
  for (std::size_t i = 0; i < vertexValues.size(); ++i)
  {
    if (!std::isfinite(vertexValues[i]) || vertexValues[i] <= 0.0)
    {
      std::ostringstream msg;
      msg << "density must be finite and > 0, got " << vertexValues[i] << " at vertex " << i;
      throw InvalidDensityError(msg.str());
    }
  }
  Density d;
  d.TheKind = Kind::PiecewiseLinear;
  d.VertexValues = std::make_shared<const std::vector<double>>(std::move(vertexValues));
  return d;
}

Density Density::function(Callable rho, int subdivisions, bool threadSafe)
{
  if (!rho)
  {
    throw InvalidDensityError("density function is empty");
  }
  if (subdivisions < 0 || subdivisions > 6)
  {
    throw InvalidArgumentError("density quadrature subdivisions must be in [0, 6], got " +
      std::to_string(subdivisions));
  }
  Density d;
  d.TheKind = Kind::Function;
  d.TheCallable = std::make_shared<const Callable>(std::move(rho));
  d.Subdivisions = subdivisions;
  d.ThreadSafe = threadSafe;
  return d;
}

double Density::evaluate(const Eigen::Vector3d& x) const
{
  switch (TheKind)
  {
    case Kind::Constant:
      return Value;
    case Kind::Function:
    {
      const double value = (*TheCallable)(x);
      if (!std::isfinite(value) || value <= 0.0)
      {
        std::ostringstream msg;
        msg << "density must be finite and > 0, got " << value << " at (" << x.x() << ", "
            << x.y() << ", " << x.z() << ")";
        throw InvalidDensityError(msg.str());
      }
      return value;
    }
    case Kind::PiecewiseLinear:
      break;
  }
  throw InvalidDensityError(
    "a piecewise-linear density is defined by mesh vertex values, not pointwise");
}

void Density::checkVertexCount(std::size_t numberOfVertices) const
{
  if (TheKind == Kind::PiecewiseLinear && VertexValues->size() != numberOfVertices)
  {
    std::ostringstream msg;
    msg << "piecewise-linear density has " << VertexValues->size()
        << " values but the domain mesh has " << numberOfVertices << " vertices";
    throw InvalidDensityError(msg.str());
  }
}

} // namespace cvt
