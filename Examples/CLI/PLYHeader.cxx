#include "PLYHeader.h"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

namespace cvtcli
{
namespace
{

struct Property
{
  std::string Name;
  int Size = 0;      // bytes of a scalar, or of each list item
  int CountSize = 0; // list: bytes of the item count; 0: a scalar
};

struct Element
{
  std::string Name;
  long long Count = 0;
  std::vector<Property> Properties;
};

/// Bytes of a PLY scalar type, 0 for an unknown name.
int typeSize(const std::string& type)
{
  static const struct
  {
    const char* Name;
    int Size;
  } types[] = { { "char", 1 }, { "uchar", 1 }, { "int8", 1 }, { "uint8", 1 }, { "short", 2 },
    { "ushort", 2 }, { "int16", 2 }, { "uint16", 2 }, { "int", 4 }, { "uint", 4 }, { "float", 4 },
    { "int32", 4 }, { "uint32", 4 }, { "float32", 4 }, { "double", 8 }, { "float64", 8 } };
  for (const auto& t : types)
  {
    if (type == t.Name)
    {
      return t.Size;
    }
  }
  return 0;
}

std::string at(long long line, const std::string& text)
{
  return "line " + std::to_string(line) + ": " + text;
}

/// An unsigned list count of `size` bytes at `data` in the file's byte order.
long long readCount(const unsigned char* data, int size, bool bigEndian)
{
  unsigned long long value = 0;
  for (int b = 0; b < size; ++b)
  {
    const int index = bigEndian ? b : size - 1 - b;
    value = (value << 8) | data[index];
  }
  // Signed count types: a negative count reads as huge and is refused.
  return static_cast<long long>(value);
}

std::string checkASCIIData(std::istream& in, long long line, const std::vector<Element>& elements)
{
  std::string text;
  for (const Element& element : elements)
  {
    for (long long item = 0; item < element.Count; ++item)
    {
      if (!std::getline(in, text))
      {
        return at(line + 1,
          "the file ends at item " + std::to_string(item) + " of the " +
            std::to_string(element.Count) + " of element '" + element.Name + "'");
      }
      ++line;
      std::istringstream words(text);
      std::string word;
      for (const Property& property : element.Properties)
      {
        long long values = 1;
        if (property.CountSize > 0)
        {
          if (!(words >> word))
          {
            return at(line, "element '" + element.Name + "' item " + std::to_string(item) +
                " lacks the count of list '" + property.Name + "'");
          }
          char* end = nullptr;
          values = std::strtoll(word.c_str(), &end, 10);
          if (*end != '\0' || values < 0 || values > (1 << 20))
          {
            return at(line, "element '" + element.Name + "' item " + std::to_string(item) +
                ": '" + word + "' is not a list length for '" + property.Name + "'");
          }
        }
        for (long long v = 0; v < values; ++v)
        {
          if (!(words >> word))
          {
            return at(line, "element '" + element.Name + "' item " + std::to_string(item) +
                " has fewer values than the header declares (property '" + property.Name + "')");
          }
        }
      }
    }
  }
  return "";
}

std::string checkBinaryData(std::istream& in, const std::vector<Element>& elements, bool bigEndian)
{
  const std::vector<unsigned char> data(
    (std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t offset = 0;
  const auto truncated = [&](const Element& element, long long item) {
    return "the binary data ends inside item " + std::to_string(item) + " of the " +
      std::to_string(element.Count) + " of element '" + element.Name + "' (" +
      std::to_string(data.size()) + " bytes after the header)";
  };
  for (const Element& element : elements)
  {
    for (long long item = 0; item < element.Count; ++item)
    {
      for (const Property& property : element.Properties)
      {
        long long bytes = property.Size;
        if (property.CountSize > 0)
        {
          if (offset + static_cast<std::size_t>(property.CountSize) > data.size())
          {
            return truncated(element, item);
          }
          const long long count = readCount(data.data() + offset, property.CountSize, bigEndian);
          offset += static_cast<std::size_t>(property.CountSize);
          if (count < 0 || count > (1 << 20))
          {
            return "element '" + element.Name + "' item " + std::to_string(item) +
              " has a list '" + property.Name + "' of " + std::to_string(count) + " values";
          }
          bytes = count * property.Size;
        }
        if (offset + static_cast<std::size_t>(bytes) > data.size())
        {
          return truncated(element, item);
        }
        offset += static_cast<std::size_t>(bytes);
      }
    }
  }
  return "";
}

} // namespace

std::string checkPLYFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::string text;
  if (!std::getline(in, text))
  {
    return "the file is empty";
  }
  if (!text.empty() && text.back() == '\r')
  {
    text.pop_back();
  }
  if (text != "ply")
  {
    return at(1, "a PLY file starts with the line 'ply'");
  }
  long long line = 1;
  std::string format;
  std::vector<Element> elements;
  bool ended = false;
  while (!ended && std::getline(in, text))
  {
    ++line;
    if (!text.empty() && text.back() == '\r')
    {
      text.pop_back();
    }
    std::istringstream words(text);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header")
    {
      ended = true;
    }
    else if (keyword == "format")
    {
      std::string version;
      words >> format >> version;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
      {
        return at(line, "unknown format '" + format + "'");
      }
    }
    else if (keyword == "element")
    {
      Element element;
      words >> element.Name >> element.Count;
      if (!words || element.Count < 0)
      {
        return at(line, "an element needs a name and a count: '" + text + "'");
      }
      elements.push_back(element);
    }
    else if (keyword == "property")
    {
      if (elements.empty())
      {
        return at(line, "a property before any element");
      }
      Property property;
      std::string type;
      words >> type;
      if (type == "list")
      {
        std::string countType, itemType;
        words >> countType >> itemType;
        property.CountSize = typeSize(countType);
        property.Size = typeSize(itemType);
        if (property.CountSize == 0 || property.Size == 0)
        {
          return at(line, "unknown list types '" + countType + " " + itemType + "'");
        }
      }
      else if ((property.Size = typeSize(type)) == 0)
      {
        return at(line, "unknown property type '" + type + "'");
      }
      words >> property.Name;
      elements.back().Properties.push_back(property);
    }
    // Other lines (Blender 2.4 wrote "Created by ..." without "comment")
    // are skipped, as VTK skips them.
  }
  if (!ended)
  {
    return "the header has no 'end_header' line";
  }
  if (format.empty())
  {
    return "the header has no 'format' line";
  }
  const Element* vertices = nullptr;
  for (const Element& element : elements)
  {
    if (element.Name == "vertex")
    {
      vertices = &element;
    }
  }
  if (!vertices)
  {
    return "the header declares no 'vertex' element";
  }
  for (const char* axis : { "x", "y", "z" })
  {
    bool found = false;
    for (const Property& property : vertices->Properties)
    {
      if (property.Name == axis)
      {
        if (property.CountSize > 0)
        {
          return std::string("the vertex property '") + axis + "' is a list";
        }
        found = true;
      }
    }
    if (!found)
    {
      return std::string("the vertex element has no property '") + axis + "'";
    }
  }
  for (const Property& property : vertices->Properties)
  {
    if (property.CountSize > 0)
    {
      return "the vertex element has a list property '" + property.Name +
        "' (a missing 'element face' line?)";
    }
  }
  return format == "ascii" ? checkASCIIData(in, line, elements)
                           : checkBinaryData(in, elements, format == "binary_big_endian");
}

} // namespace cvtcli
