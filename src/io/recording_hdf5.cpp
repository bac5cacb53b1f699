// The typed HDF5 helpers of hdf5_handle.hpp: attributes, datasets, errors.
#include <algorithm>
#include <cstdint>

#include "hdf5_handle.hpp"
#include "midhmi/core/error.hpp"

namespace midhmi::io::h5 {
namespace {

herr_t innermost(unsigned n, const H5E_error2_t* e, void* data) {
  // Walked upward, the first entry is where the error was first detected:
  // the one that says what is wrong with the file, not which API failed.
  if (n == 0 && e->desc) *static_cast<std::string*>(data) = e->desc;
  return 0;
}

// A variable-length UTF-8 string type for memory and file alike.
Type vlen_string(const Where& where) {
  Type t(check(H5Tcopy(H5T_C_S1), where, "cannot make a string type"));
  check(H5Tset_size(t.get(), H5T_VARIABLE), where, "cannot make a string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), where, "cannot make a string type");
  return t;
}

void reclaim(hid_t type, hid_t space, void* buf) {
#if H5_VERSION_GE(1, 12, 0)
  H5Treclaim(type, space, H5P_DEFAULT, buf);
#else
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf);
#endif
}

std::string attr_path(const std::string& obj_path, const std::string& name) {
  return "attribute '" + name + "' of '" + obj_path + "'";
}

// Writes a new attribute of `file_type`/`space` from `data` in `mem_type`.
void put_attr(hid_t obj, const std::string& obj_path, const std::string& name, hid_t file_type, hid_t mem_type,
              hid_t space, const void* data, const Where& where) {
  const std::string what = attr_path(obj_path, name);
  Attr a(
      check(H5Acreate2(obj, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), where, "cannot create " + what));
  check(H5Awrite(a.get(), mem_type, data), where, "cannot write " + what);
}

struct OpenAttr {
  Attr attr;
  Type type;
  TypeInfo info;
  std::vector<hsize_t> dims;  // empty: scalar
};

std::optional<OpenAttr> open_attr(hid_t obj, const std::string& name, const std::string& what, const Where& where) {
  const htri_t exists = H5Aexists(obj, name.c_str());
  check(exists, where, "cannot look up " + what);
  if (!exists) return std::nullopt;
  OpenAttr a;
  a.attr = Attr(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), where, "cannot open " + what));
  a.type = Type(check(H5Aget_type(a.attr.get()), where, "cannot read the type of " + what));
  a.info = type_info(a.type.get());
  Space space(check(H5Aget_space(a.attr.get()), where, "cannot read the shape of " + what));
  const int rank = check(H5Sget_simple_extent_ndims(space.get()), where, "cannot read the shape of " + what);
  a.dims.resize(static_cast<std::size_t>(rank));
  if (rank > 0) check(H5Sget_simple_extent_dims(space.get(), a.dims.data(), nullptr), where, "cannot read " + what);
  return a;
}

[[noreturn]] void bad(const Where& where, const std::string& what) { throw InputError(where.file + ": " + what); }

void require_scalar(const OpenAttr& a, const std::string& what, const Where& where) {
  if (!a.dims.empty()) bad(where, what + " has shape " + shape_string(a.dims) + ", expected a scalar");
}

// Strings of a string-typed attribute, variable or fixed length.
std::vector<std::string> strings_of(const OpenAttr& a, std::size_t count, const std::string& what, const Where& where) {
  std::vector<std::string> out;
  out.reserve(count);
  // A damaged file can disagree with itself: the shape said `count`, the
  // dataspace or the stored bytes another size. HDF5 would copy them anyway.
  {
    Space space(check(H5Aget_space(a.attr.get()), where, "cannot read the shape of " + what));
    const hssize_t points = H5Sget_simple_extent_npoints(space.get());
    if (points < 0 || std::size_t(points) != count)
      bad(where, what + " holds " + std::to_string(points) + " strings, its shape says " + std::to_string(count));
  }
  // In the file a variable-length string is a global-heap reference of
  // 4 + sizeof(address) + 4 bytes; libhdf5 1.10 reads that many whatever is stored.
  std::size_t per_string = a.info.size;
  if (a.info.is_vlen_string) {
    File file(check(H5Iget_file_id(a.attr.get()), where, "cannot read " + what));
    Plist plist(check(H5Fget_create_plist(file.get()), where, "cannot read " + what));
    std::size_t sizeof_addr = 0, sizeof_size = 0;
    check(H5Pget_sizes(plist.get(), &sizeof_addr, &sizeof_size), where, "cannot read " + what);
    per_string = 8 + sizeof_addr;
  }
  if (H5Aget_storage_size(a.attr.get()) != hsize_t(per_string * count))
    bad(where, what + " stores " + std::to_string(H5Aget_storage_size(a.attr.get())) + " bytes for " + std::to_string(count) +
                   " strings of " + std::to_string(per_string));
  if (a.info.is_vlen_string) {
    Type mem = vlen_string(where);
    std::vector<char*> ptrs(count, nullptr);
    check(H5Aread(a.attr.get(), mem.get(), ptrs.data()), where, "cannot read " + what);
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    Space space(H5Aget_space(a.attr.get()));
    reclaim(mem.get(), space.get(), ptrs.data());
    return out;
  }
  // Fixed length: read as stored and drop the padding (NUL or spaces).
  const std::size_t n = a.info.size;
  std::vector<char> buf(n * count + 1, '\0');
  Type mem(check(H5Tcopy(a.type.get()), where, "cannot read " + what));
  check(H5Aread(a.attr.get(), mem.get(), buf.data()), where, "cannot read " + what);
  const bool space_padded = H5Tget_strpad(a.type.get()) == H5T_STR_SPACEPAD;
  for (std::size_t i = 0; i < count; ++i) {
    std::string s(buf.data() + i * n, n);
    s = s.substr(0, s.find('\0'));
    if (space_padded) s.erase(s.find_last_not_of(' ') + 1);
    out.push_back(std::move(s));
  }
  return out;
}

// Rows [first, first + rows) of a dataset, whole in its other dimensions: the
// dataset's space with that block selected, and a memory space of the block's
// shape. None for a block without elements, which HDF5 rejects as a selection.
struct RowBlock {
  Space file;
  Space mem;
};
std::optional<RowBlock> select_rows(hid_t dataset, hsize_t first, hsize_t rows, const std::string& what,
                                    const Where& where) {
  Space file_space(check(H5Dget_space(dataset), where, what));
  const int rank = check(H5Sget_simple_extent_ndims(file_space.get()), where, what);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(std::size_t(rank), 0);
  check(H5Sget_simple_extent_dims(file_space.get(), dims.data(), nullptr), where, what);
  start[0] = first;
  dims[0] = rows;
  for (hsize_t d : dims) {
    if (d == 0) return std::nullopt;
  }
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, dims.data(), nullptr), where,
        what);
  Space mem_space(check(H5Screate_simple(rank, dims.data(), nullptr), where, what));
  return RowBlock{std::move(file_space), std::move(mem_space)};
}

}  // namespace

std::string last_error() {
  std::string desc;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &desc);
  return desc;
}

void fail(const Where& where, const std::string& what) {
  const std::string detail = last_error();
  const std::string message = where.file + ": " + what + (detail.empty() ? "" : " (HDF5: " + detail + ")");
  if (where.reading) throw InputError(message);
  throw Error(message);
}

void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, std::string_view value,
                const Where& where) {
  Type t = vlen_string(where);
  Space scalar(check(H5Screate(H5S_SCALAR), where, "cannot create a dataspace"));
  const std::string copy(value);
  const char* p = copy.c_str();
  put_attr(obj, obj_path, name, t.get(), t.get(), scalar.get(), &p, where);
}

void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, double value, const Where& where) {
  Space scalar(check(H5Screate(H5S_SCALAR), where, "cannot create a dataspace"));
  put_attr(obj, obj_path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalar.get(), &value, where);
}

void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, std::int32_t value,
                const Where& where) {
  Space scalar(check(H5Screate(H5S_SCALAR), where, "cannot create a dataspace"));
  put_attr(obj, obj_path, name, H5T_STD_I32LE, H5T_NATIVE_INT32, scalar.get(), &value, where);
}

void write_attr(hid_t obj, const std::string& obj_path, const std::string& name, const std::vector<std::string>& values,
                const Where& where) {
  Type t = vlen_string(where);
  const hsize_t n = values.size();
  Space space(check(H5Screate_simple(1, &n, nullptr), where, "cannot create a dataspace"));
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  put_attr(obj, obj_path, name, t.get(), t.get(), space.get(), ptrs.data(), where);
}

Group create_group(hid_t parent, const std::string& parent_path, const std::string& name, const Where& where) {
  const std::string path = (parent_path == "/" ? "/" : parent_path + "/") + name;
  // No modification times in object headers: the same recording gives the same bytes.
  Plist gcpl(check(H5Pcreate(H5P_GROUP_CREATE), where, "cannot create group '" + path + "'"));
  check(H5Pset_obj_track_times(gcpl.get(), false), where, "cannot create group '" + path + "'");
  return Group(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), where,
                     "cannot create group '" + path + "'"));
}

Dataset create_dataset(hid_t parent, const std::string& path, const std::string& name, const DatasetSpec& spec,
                       const Where& where) {
  const std::string what = "dataset '" + path + "/" + name + "'";
  const int rank = int(spec.dims.size());
  std::vector<hsize_t> max = spec.dims;
  if (spec.chunk_rows > 0) max[0] = H5S_UNLIMITED;
  Space space(check(H5Screate_simple(rank, spec.dims.data(), max.data()), where, "cannot create " + what));
  Plist dcpl(check(H5Pcreate(H5P_DATASET_CREATE), where, "cannot create " + what));
  check(H5Pset_obj_track_times(dcpl.get(), false), where, "cannot create " + what);  // reproducible bytes
  if (spec.chunk_rows > 0) {
    std::vector<hsize_t> chunk = spec.dims;
    chunk[0] = spec.chunk_rows;
    for (auto& c : chunk) c = std::max<hsize_t>(c, 1);
    check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), where, "cannot set the chunks of " + what);
  }
  if (spec.fill)
    check(H5Pset_fill_value(dcpl.get(), spec.fill_type, spec.fill), where, "cannot set the fill of " + what);
  return Dataset(
      check(H5Dcreate2(parent, name.c_str(), spec.file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), where,
            "cannot create " + what));
}

void write_rows(hid_t dataset, const std::string& path, hsize_t first, hsize_t rows, hid_t mem_type, const void* data,
                const Where& where) {
  if (rows == 0) return;
  const std::string what = "cannot write dataset '" + path + "'";
  const auto block = select_rows(dataset, first, rows, what, where);
  if (!block) return;  // nothing to write
  check(H5Dwrite(dataset, mem_type, block->mem.get(), block->file.get(), H5P_DEFAULT, data), where, what);
}

bool has_link(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

H5I_type_t object_kind(hid_t parent, const std::string& name) {
  Object o(H5Oopen(parent, name.c_str(), H5P_DEFAULT));
  return o ? H5Iget_type(o.get()) : H5I_BADID;
}

std::vector<std::string> link_names(hid_t group, const std::string& path, const Where& where) {
  H5G_info_t info;
  check(H5Gget_info(group, &info), where, "cannot list group '" + path + "'");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n = check(H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT),
                            where, "cannot list group '" + path + "'");
    std::string name(std::size_t(n) + 1, '\0');
    check(H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT), where,
          "cannot list group '" + path + "'");
    name.resize(std::size_t(n));
    names.push_back(std::move(name));
  }
  return names;
}

TypeInfo type_info(hid_t type) {
  TypeInfo t;
  t.cls = H5Tget_class(type);
  t.size = H5Tget_size(type);
  if (t.cls == H5T_INTEGER) t.is_signed = H5Tget_sign(type) == H5T_SGN_2;
  if (t.cls == H5T_STRING) t.is_vlen_string = H5Tis_variable_str(type) > 0;
  return t;
}

std::string TypeInfo::describe() const {
  switch (cls) {
    case H5T_INTEGER:
      return (is_signed ? "int" : "uint") + std::to_string(8 * size);
    case H5T_FLOAT:
      return "float" + std::to_string(8 * size);
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_ARRAY:
      return "array";
    case H5T_VLEN:
      return "vlen";
    case H5T_OPAQUE:
      return "opaque";
    case H5T_BITFIELD:
      return "bitfield";
    case H5T_REFERENCE:
      return "reference";
    default:
      return "unknown";
  }
}

std::string shape_string(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + "]";
}

std::optional<std::string> read_string_attr(hid_t obj, const std::string& name, const std::string& what,
                                            const Where& where) {
  auto a = open_attr(obj, name, what, where);
  if (!a) return std::nullopt;
  if (a->info.cls != H5T_STRING) bad(where, what + " has dtype " + a->info.describe() + ", expected a string");
  require_scalar(*a, what, where);
  return strings_of(*a, 1, what, where).front();
}

std::optional<double> read_number_attr(hid_t obj, const std::string& name, const std::string& what,
                                       const Where& where) {
  auto a = open_attr(obj, name, what, where);
  if (!a) return std::nullopt;
  if (a->info.cls != H5T_FLOAT && !a->info.is_integer())
    bad(where, what + " has dtype " + a->info.describe() + ", expected a number");
  require_scalar(*a, what, where);
  double v = 0;
  check(H5Aread(a->attr.get(), H5T_NATIVE_DOUBLE, &v), where, "cannot read " + what);
  return v;
}

std::optional<std::int64_t> read_integer_attr(hid_t obj, const std::string& name, const std::string& what,
                                              const Where& where) {
  auto a = open_attr(obj, name, what, where);
  if (!a) return std::nullopt;
  if (!a->info.is_integer()) bad(where, what + " has dtype " + a->info.describe() + ", expected an integer");
  require_scalar(*a, what, where);
  if (!a->info.is_signed && a->info.size == 8) {
    // HDF5 would clip a uint64 past int64's range without a word.
    std::uint64_t u = 0;
    check(H5Aread(a->attr.get(), H5T_NATIVE_UINT64, &u), where, "cannot read " + what);
    if (u > std::uint64_t(INT64_MAX)) bad(where, what + " = " + std::to_string(u) + " is out of range");
    return std::int64_t(u);
  }
  std::int64_t v = 0;
  check(H5Aread(a->attr.get(), H5T_NATIVE_INT64, &v), where, "cannot read " + what);
  return v;
}

std::optional<std::vector<std::string>> read_string_array_attr(hid_t obj, const std::string& name,
                                                               const std::string& what, const Where& where) {
  auto a = open_attr(obj, name, what, where);
  if (!a) return std::nullopt;
  if (a->info.cls != H5T_STRING) bad(where, what + " has dtype " + a->info.describe() + ", expected strings");
  if (a->dims.size() != 1) bad(where, what + " has shape " + shape_string(a->dims) + ", expected [M]");
  return strings_of(*a, std::size_t(a->dims[0]), what, where);
}

void read_rows(hid_t dataset, const std::string& path, hsize_t rows, hid_t mem_type, void* out, const Where& where) {
  if (rows == 0) return;
  const std::string what = "cannot read dataset '" + path + "'";
  const auto block = select_rows(dataset, 0, rows, what, where);
  if (!block) return;  // nothing to read
  check(H5Dread(dataset, mem_type, block->mem.get(), block->file.get(), H5P_DEFAULT, out), where, what);
}

namespace {

// a * b, saturated at HSIZE_UNDEF (a damaged file's dimensions overflow).
hsize_t times(hsize_t a, hsize_t b) { return b != 0 && a > HSIZE_UNDEF / b ? HSIZE_UNDEF : a * b; }

}  // namespace

hsize_t check_storage_in_file(hid_t dataset, const std::string& path, hsize_t rows, std::uintmax_t file_size,
                              const Where& where) {
  const std::string what = "cannot inspect the storage of dataset '" + path + "'";
  const auto past_end = [&](haddr_t addr, hsize_t size, const std::string& part) {
    if (addr == HADDR_UNDEF || addr + size <= file_size) return;
    bad(where, "dataset '" + path + "': " + part + " lies past the end of the file (bytes " + std::to_string(addr) +
                   " + " + std::to_string(size) + " > " + std::to_string(file_size) + "): the file is truncated");
  };
  Plist dcpl(check(H5Dget_create_plist(dataset), where, what));
  Space space(check(H5Dget_space(dataset), where, what));
  const int rank = check(H5Sget_simple_extent_ndims(space.get()), where, what);
  if (rank == 0) return rows;
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), where, what);
  hsize_t row_elements = 1;  // elements per row
  for (std::size_t d = 1; d < dims.size(); ++d) row_elements = times(row_elements, dims[d]);
  if (row_elements == 0) return rows;

  Type type(check(H5Dget_type(dataset), where, what));
  const hsize_t element_bytes = std::max<hsize_t>(1, H5Tget_size(type.get()));
  const H5D_layout_t layout = H5Pget_layout(dcpl.get());
  if (layout == H5D_CONTIGUOUS || layout == H5D_COMPACT) {
    // Compact data lives in the object header, which HDF5 reads whole.
    const hsize_t storage = H5Dget_storage_size(dataset);
    if (layout == H5D_CONTIGUOUS) past_end(H5Dget_offset(dataset), storage, "its data");
    return storage / times(row_elements, element_bytes);
  }
  // A virtual dataset's rows live in other datasets, perhaps other files,
  // and its shape bounds nothing: a recording is never one.
  if (layout == H5D_VIRTUAL)
    bad(where, "dataset '" + path + "' has a virtual layout (its data would be in other datasets); a recording's "
                   "datasets are chunked or contiguous");
  if (layout != H5D_CHUNKED) fail(where, what);
  std::vector<hsize_t> chunk(static_cast<std::size_t>(rank)), offset(static_cast<std::size_t>(rank));
  check(H5Pget_chunk(dcpl.get(), rank, chunk.data()), where, what);
  hsize_t chunk_elements = 1;
  for (const hsize_t c : chunk) chunk_elements = times(chunk_elements, c);
  const hsize_t chunk_bytes = times(chunk_elements, element_bytes);
  // An unfiltered chunk stores its whole shape, edge chunks included; a
  // filtered one (another writer's compression) is trusted to decode to it.
  const bool unfiltered = H5Pget_nfilters(dcpl.get()) == 0;
  // Visit the chunks that are stored, not every chunk the shape allows: a
  // damaged file may declare 2^60 rows, and what it stores is bounded by its size.
  hsize_t stored = 0;
  check(H5Dget_num_chunks(dataset, space.get(), &stored), where, what);
  for (hsize_t i = 0; i < stored; ++i) {
    unsigned mask = 0;
    haddr_t addr = HADDR_UNDEF;
    hsize_t size = 0;
    check(H5Dget_chunk_info(dataset, space.get(), i, offset.data(), &mask, &addr, &size), where, what);
    if (offset[0] >= rows) continue;  // beyond the rows read (a cut file's unflushed tail)
    const std::string part = std::string("the chunk at rows ").append(std::to_string(offset[0])) + ".." +
                             std::to_string(offset[0] + chunk[0] - 1);
    past_end(addr, size, part);
    // Unchecked, the declared chunk shape, not the stored bytes, would size
    // what the reader allocates: a damaged chunk shape asks for gigabytes.
    if (unfiltered && size != chunk_bytes)
      bad(where, "dataset '" + path + "': " + part + " stores " + std::to_string(size) +
                     " bytes, but an unfiltered chunk of its shape stores " + std::to_string(chunk_bytes) +
                     ": the file is damaged");
  }
  return times(stored, chunk_elements) / row_elements;
}

}  // namespace midhmi::io::h5
