// The data-section readers of the legacy scan (tvLegacyScanScanner.h): the
// METADATA block after an array, FIELD data, string FIELD arrays, walked as
// VTK 9.1's vtkDataReader reads them.
#include "tvLegacyScanScanner.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace tvlegacy
{
namespace detail
{
void Scanner::metadata(long long comps)
{
  std::size_t pos = p, q = p;
  for (; q < b.size(); ++q)
  {
    if (b[q] == '\n')
      pos = q + 1;
    else if (b[q] != ' ' && b[q] != '\r')
      break;
    else if (q - pos >= 255)
      fail(q, "a run of 256 blanks after an array (VTK's reader loops on it)");
  }
  if (b.size() - pos < 8 || lower(b.substr(pos, 8)) != "metadata")
    return;
  p = pos;
  const std::string saved = where;
  where += " METADATA";
  line();
  while (p < b.size())
  {
    const std::size_t at = p;
    const std::string l = lower(line());
    if (l.empty())
      break;
    if (l.compare(0, 15, "component_names") == 0)
    {
      for (long long i = 0; i < comps; ++i)
      {
        if (p >= b.size())
          fail(p, "the file ends in the component names");
        line();
      }
    }
    else if (l.compare(0, 11, "information") == 0)
    {
      int keys = 0;
      if (std::sscanf(l.c_str(), "information %d", &keys) != 1 || keys < 0 || keys > 1000)
        fail(at, "an INFORMATION line without a valid key count");
      for (int k = 0; k < keys; ++k)
      {
        const std::size_t nameAt = p;
        const std::string name = line();
        if (name.compare(0, 5, "NAME ") != 0 || p >= b.size())
          fail(nameAt, "INFORMATION key " + std::to_string(k) + " has no NAME line");
        const std::size_t dataAt = p;
        const std::string data = line();
        char* s = const_cast<char*>(data.c_str());
        if (data.compare(0, 5, "DATA ") != 0)
          fail(dataAt, "INFORMATION key " + std::to_string(k) + " has no DATA line");
        std::vector<std::string> tokens;
        for (char* t = std::strtok(s + 5, " \t\r"); t; t = std::strtok(nullptr, " \t\r"))
          tokens.emplace_back(t);
        const char* t0 = tokens.empty() ? "" : tokens[0].c_str();
        const bool lead = !tokens.empty() && integerToken(t0, t0 + tokens[0].size());
        char keyName[256] = "", location[256] = "";
        const KeyKind kind = lookup && std::sscanf(name.c_str(), "NAME %255s LOCATION %255s", keyName, location) == 2
          ? lookup(keyName, location)
          : KeyKind::Unknown;
        if (kind == KeyKind::Number && tokens.size() == 1 && decimalToken(t0, t0 + tokens[0].size()))
          continue; // "DATA v" of a one-number key
        if (kind == KeyKind::StringVector && lead && tokens.size() == 1)
        {
          const long long n = std::atoll(t0);
          if (n < 0 || n > 1000000)
            fail(dataAt, "INFORMATION key " + std::to_string(k) + ": a string vector of " + tokens[0] + " values");
          for (long long i = 0; i < n; ++i)
          {
            if (p >= b.size())
              fail(p, "INFORMATION key " + std::to_string(k) + ": the file ends in its strings");
            line();
          }
          continue;
        }
        if (tokens.empty() || (lead && tokens.size() == 1 && std::atoll(t0) != 0))
          fail(dataAt, "INFORMATION key " + std::to_string(k) + ": a DATA line VTK reads by the key's type");
        if (lead && tokens.size() > 1 && std::strtoll(t0, nullptr, 10) != static_cast<long long>(tokens.size()) - 1)
          fail(dataAt, "INFORMATION key " + std::to_string(k) + ": DATA announces " + tokens[0] + " values, " +
              std::to_string(tokens.size() - 1) + " follow");
        for (std::size_t i = 1; lead && i < tokens.size(); ++i)
          if (!decimalToken(tokens[i].c_str(), tokens[i].c_str() + tokens[i].size()))
            fail(dataAt, "INFORMATION key " + std::to_string(k) + ": DATA value '" + tokens[i] + "' is not a number");
      }
    }
  }
  where = saved;
}

void Scanner::field(long long tuples)
{
  const std::string saved = where;
  word("the field name");
  const long long n = integer("the array count", 0, INT_MAX);
  for (long long i = 0; i < n; ++i)
  {
    where = saved + (saved.empty() ? "" : ", ") + "FIELD array " + std::to_string(i);
    const std::string name = word("the array name");
    if (name == "NULL_ARRAY")
      continue;
    where = saved + (saved.empty() ? "" : ", ") + "FIELD array " + shown(name.data(), name.size());
    const long long comps = integer("the component count", 1, INT_MAX);
    const std::size_t at = p;
    const long long nt = integer("the tuple count", 0, LLONG_MAX);
    if (tuples >= 0 && nt != tuples)
      fail(at, std::to_string(nt) + " tuples, " + std::to_string(tuples) + " expected");
    const std::size_t typeAt = p;
    const std::string type = lower(word("the type"));
    if (type == "string" || type == "utf8_string")
    {
      strings(nt, comps);
      continue;
    }
    p = typeAt;
    array(dataType("the type"), nt, comps);
  }
  where = saved;
}

void Scanner::strings(long long tuples, long long comps)
{
  const long long count = product(tuples, comps);
  if (tuples < 0 || comps < 0 || count < 0)
    fail(p, "the array size " + std::to_string(tuples) + " x " + std::to_string(comps) + " overflows");
  if (out.binary)
  {
    newline();
    for (long long i = 0; i < count; ++i)
    {
      if (p >= b.size())
        fail(p, "the file ends after " + std::to_string(i) + " of the " + std::to_string(count) + " strings");
      const unsigned char first = static_cast<unsigned char>(b[p]);
      const int size = (first >> 6) == 3 ? 1 : (first >> 6) == 2 ? 2 : (first >> 6) == 1 ? 4 : 0;
      if (size == 0)
        fail(p, "string " + std::to_string(i) + " has an 8-byte length (VTK 9.1 misreads it)");
      if (b.size() - p < static_cast<std::size_t>(size))
        fail(p, "string " + std::to_string(i) + ": the file ends inside its length");
      unsigned long long length = first & 0x3f;
      for (int k = 1; k < size; ++k)
        length = (length << 8) | static_cast<unsigned char>(b[p + k]);
      p += size;
      if (length > b.size() - p)
        fail(p, "string " + std::to_string(i) + " of " + std::to_string(length) + " bytes, " +
            std::to_string(b.size() - p) + " are left");
      p += static_cast<std::size_t>(length);
    }
  }
  else
  {
    line(); // the rest of the header line
    for (long long i = 0; i < count; ++i)
    {
      if (p >= b.size())
        fail(p, "the file ends after " + std::to_string(i) + " of the " + std::to_string(count) + " strings");
      line();
    }
  }
  metadata(comps);
}
} // namespace detail
} // namespace tvlegacy
