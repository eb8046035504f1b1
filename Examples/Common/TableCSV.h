// Writes a vtkTable (e.g. vtkCVTFilter's convergence history) as CSV: a
// header of column names, then one line per row, 17 significant digits.
#ifndef CVT_EXAMPLES_TABLECSV_H
#define CVT_EXAMPLES_TABLECSV_H

#include "vtkTable.h"
#include "vtkVariant.h"

#include <fstream>
#include <iomanip>
#include <string>

namespace cvt::examples
{

/// Whether the file was written.
inline bool writeCSV(vtkTable* table, const std::string& path)
{
  std::ofstream out(path);
  out << std::setprecision(17);
  for (vtkIdType c = 0; c < table->GetNumberOfColumns(); ++c)
  {
    out << (c ? "," : "") << table->GetColumnName(c);
  }
  out << "\n";
  for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
  {
    for (vtkIdType c = 0; c < table->GetNumberOfColumns(); ++c)
    {
      out << (c ? "," : "") << table->GetValue(r, c).ToDouble();
    }
    out << "\n";
  }
  out.close();
  return static_cast<bool>(out);
}

} // namespace cvt::examples

#endif
