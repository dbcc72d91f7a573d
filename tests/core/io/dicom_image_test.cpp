#include "io/dicom_image.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcpixseq.h>
#include <dcmtk/dcmdata/dcpxitem.h>
#include <dcmtk/dcmdata/dcrleerg.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmimage/diregist.h>  // colour images for the JPEG encoder
#include <dcmtk/dcmjpeg/djencode.h>
#include <dcmtk/dcmjpeg/djrplol.h>
#include <dcmtk/dcmjpls/djencode.h>
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "io/phantom_file.h"

namespace needlelab {
namespace {

namespace fs = std::filesystem;

/// The header of a one-sample-per-pixel slice; High Bit is Bits Stored − 1.
void putHeader(DcmDataset* ds, const char* instance_uid, const char* photometric, Uint16 rows, Uint16 columns,
               Uint16 bits_allocated, Uint16 bits_stored, Uint16 representation) {
  ds->putAndInsertString(DCM_SOPClassUID, UID_SecondaryCaptureImageStorage);
  ds->putAndInsertString(DCM_SOPInstanceUID, instance_uid);
  ds->putAndInsertString(DCM_PhotometricInterpretation, photometric);
  ds->putAndInsertUint16(DCM_SamplesPerPixel, 1);
  ds->putAndInsertUint16(DCM_Rows, rows);
  ds->putAndInsertUint16(DCM_Columns, columns);
  ds->putAndInsertUint16(DCM_BitsAllocated, bits_allocated);
  ds->putAndInsertUint16(DCM_BitsStored, bits_stored);
  ds->putAndInsertUint16(DCM_HighBit, static_cast<Uint16>(bits_stored - 1));
  ds->putAndInsertUint16(DCM_PixelRepresentation, representation);
}

/// A 16-bit 4 × 3 MONOCHROME2 slice written by DCMTK, with the given spacing tag.
fs::path writeDicom(const fs::path& file, const DcmTagKey& spacing_tag, const char* spacing, bool window) {
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.1", "MONOCHROME2", 3, 4, 16, 12, 0);
  if (spacing) ds->putAndInsertString(spacing_tag, spacing);
  if (window) {
    ds->putAndInsertString(DCM_WindowCenter, "1000");
    ds->putAndInsertString(DCM_WindowWidth, "1001");
  }
  const Uint16 pixels[12] = {0, 500, 1000, 1500, 2000, 4095, 0, 0, 0, 0, 0, 600};
  ds->putAndInsertUint16Array(DCM_PixelData, pixels, 12);
  EXPECT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  return file;
}

TEST(DicomSlice, AWrittenSliceIsReadBackWithItsSpacingAndWindow) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_test";
  fs::create_directories(dir);
  // PixelSpacing is (row spacing, column spacing): y 0.5 mm between rows, x 0.25 between columns.
  const fs::path f = writeDicom(dir / "slice.dcm", DCM_PixelSpacing, "0.5\\0.25", true);
  ASSERT_TRUE(looksLikeDicom(f));
  const DicomSlice s = loadDicomSlice(f);
  EXPECT_EQ(s.width, 4);
  EXPECT_EQ(s.height, 3);
  EXPECT_EQ(s.bits_allocated, 16);
  ASSERT_TRUE(s.has_spacing);
  EXPECT_DOUBLE_EQ(s.spacing_mm[0], 0.25);
  EXPECT_DOUBLE_EQ(s.spacing_mm[1], 0.5);
  EXPECT_DOUBLE_EQ(s.window_center, 1000.0);
  EXPECT_DOUBLE_EQ(s.window_width, 1001.0);
  // The linear window: c − 0.5 − (w − 1)/2 = 500 is black, 1500 white, 1000 mid-grey.
  EXPECT_EQ(s.gray[0], 0);
  EXPECT_EQ(s.gray[1], 0);
  EXPECT_EQ(s.gray[2], 128);
  EXPECT_EQ(s.gray[3], 255);
  EXPECT_EQ(s.gray[5], 255);
  // ImagerPixelSpacing when there is no PixelSpacing; the pixel range without a window.
  const DicomSlice t = loadDicomSlice(writeDicom(dir / "imager.dcm", DCM_ImagerPixelSpacing, "0.2\\0.1", false));
  ASSERT_TRUE(t.has_spacing);
  EXPECT_DOUBLE_EQ(t.spacing_mm[0], 0.1);
  EXPECT_DOUBLE_EQ(t.window_center, 4095.0 / 2);
  EXPECT_DOUBLE_EQ(t.window_width, 4095.0);
  EXPECT_EQ(t.gray[5], 255);
  EXPECT_EQ(t.gray[0], 0);
  EXPECT_FALSE(loadDicomSlice(writeDicom(dir / "none.dcm", DCM_PixelSpacing, nullptr, true)).has_spacing);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(DicomSlice, An8BitMonochrome1SliceIsReadInverted) {
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_8bit.dcm";
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.2", "MONOCHROME1", 1, 3, 8, 8, 0);  // 0 is white
  const Uint8 pixels[4] = {10, 110, 210, 0};  // padded to an even length
  ds->putAndInsertUint8Array(DCM_PixelData, pixels, 4);
  ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  const DicomSlice s = loadDicomSlice(file);
  EXPECT_EQ(s.bits_allocated, 8);
  EXPECT_EQ(s.width, 3);
  EXPECT_FALSE(s.has_spacing);
  // The pixel range 10–210 as the window, inverted: 10 white, 210 black, 110 mid-grey.
  EXPECT_EQ(s.gray[0], 255);
  EXPECT_EQ(s.gray[2], 0);
  EXPECT_NEAR(s.gray[1], 128, 1);
  fs::remove(file);
}

TEST(DicomSlice, Signed12BitSamplesAreSignExtendedAndOverlayBitsIgnored) {
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_12bit.dcm";
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.3", "MONOCHROME2", 1, 3, 16, 12, 1);
  ds->putAndInsertString(DCM_WindowCenter, "0");
  ds->putAndInsertString(DCM_WindowWidth, "2001");
  // −1000 as 12-bit two's complement (0xC18), 0, and 1000 with an overlay bit (bit 15) set.
  const Uint16 pixels[3] = {0x0C18, 0x0000, static_cast<Uint16>(0x8000 | 1000)};
  ds->putAndInsertUint16Array(DCM_PixelData, pixels, 3);
  ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  const DicomSlice s = loadDicomSlice(file);
  EXPECT_EQ(s.gray[0], 0);    // −1000: the window's bottom
  EXPECT_EQ(s.gray[1], 128);  // 0: the centre
  EXPECT_EQ(s.gray[2], 255);  // 1000, the overlay bit ignored
  fs::remove(file);
}

TEST(DicomSlice, ACorruptFileIsRefusedWithTheFileAndTheReason) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_bad";
  fs::create_directories(dir);
  const fs::path good = writeDicom(dir / "good.dcm", DCM_PixelSpacing, "0.5\\0.5", true);
  // Cut in the middle of the pixel data.
  const auto size = fs::file_size(good);
  fs::copy_file(good, dir / "cut.dcm");
  fs::resize_file(dir / "cut.dcm", size - 10);
  try {
    (void)loadDicomSlice(dir / "cut.dcm");
    ADD_FAILURE() << "a truncated DICOM was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "cut.dcm").string()), std::string::npos) << e.what();
  }
  // A well-formed file whose pixel data is shorter than Rows × Columns.
  {
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile(good.c_str()).good());
    ff.getDataset()->putAndInsertUint16(DCM_Rows, 300);
    ASSERT_TRUE(ff.saveFile((dir / "short.dcm").c_str(), EXS_LittleEndianExplicit).good());
  }
  try {
    (void)loadDicomSlice(dir / "short.dcm");
    ADD_FAILURE() << "pixel data shorter than the image was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("shorter than Rows"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "text.dcm") << "not a DICOM file at all";
  try {
    (void)loadDicomSlice(dir / "text.dcm");
    ADD_FAILURE() << "a text file was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable DICOM file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(looksLikeDicom(dir / "text.dcm"));
  fs::remove_all(dir);
}

/// An 8-bit MONOCHROME2 slice of rows × columns × frames, its pixel data `pixels` bytes of
/// zeros, deflate-compressed (Deflated Explicit VR Little Endian).
fs::path writeDeflatedDicom(const fs::path& file, Uint16 rows, Uint16 columns, const char* frames,
                            std::size_t pixels) {
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.4", "MONOCHROME2", rows, columns, 8, 8, 0);
  if (frames) ds->putAndInsertString(DCM_NumberOfFrames, frames);
  const std::vector<Uint8> zeros(pixels, 0);
  ds->putAndInsertUint8Array(DCM_PixelData, zeros.data(), zeros.size());
  EXPECT_TRUE(ff.saveFile(file.c_str(), EXS_DeflatedLittleEndianExplicit).good());
  return file;
}

TEST(DicomSlice, AnImageBeyondThePixelLimitIsRefusedFromItsHeaderBeforeDecoding) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_huge";
  fs::create_directories(dir);
  auto refusal = [](const fs::path& f) {
    try {
      (void)loadDicomSlice(f);
    } catch (const ImageError& e) {
      return std::string(e.what());
    }
    return std::string("read");
  };
  // A real image one column beyond 8192 × 8192, compressed to a few hundred kB: refused with
  // its size (it was decoded into 9 bytes a pixel before). At the limit, it is read.
  const fs::path beyond =
      writeDeflatedDicom(dir / "beyond.dcm", 8192, 8193, nullptr, std::size_t{8192} * 8193);
  EXPECT_LT(fs::file_size(beyond), std::uintmax_t{2} << 20);
  EXPECT_NE(refusal(beyond).find(beyond.string() +
                                 ": 8193 × 8192 pixels, more than the 67108864 pixels (8192 × "
                                 "8192) NeedleLab reads"),
            std::string::npos)
      << refusal(beyond);
  // The 20000 × 20000 of the review, from the header alone (its pixel data is never reached),
  // and a multi-frame image whose frames together pass the limit.
  const fs::path huge = writeDeflatedDicom(dir / "huge.dcm", 20000, 20000, nullptr, 16);
  EXPECT_NE(refusal(huge).find("huge.dcm: 20000 × 20000 pixels, more than"), std::string::npos)
      << refusal(huge);
  const fs::path frames = writeDeflatedDicom(dir / "frames.dcm", 4096, 4096, "5", 16);
  EXPECT_NE(refusal(frames).find("frames.dcm: 4096 × 4096 pixels × 5 frames, more than"),
            std::string::npos)
      << refusal(frames);
  EXPECT_EQ(imageSizeProblem(8192, 8192), "");
  EXPECT_NE(imageSizeProblem(8192, 8193), "");
  EXPECT_NE(imageSizeProblem(std::int64_t{1} << 31, std::int64_t{1} << 31, std::int64_t{1} << 31),
            "");  // no overflow
  // A small deflated slice is read as before.
  const DicomSlice small = loadDicomSlice(writeDeflatedDicom(dir / "small.dcm", 3, 4, nullptr, 12));
  EXPECT_EQ(small.width, 4);
  EXPECT_EQ(small.height, 3);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(BackgroundImage, APixelMapsToItsMmPositionAndTheFileIsRelativeToThePhantom) {
  BackgroundImage b{"slice.png", true, {{0.2, 0.3}}, {{-5.0, 12.0}}, 0.6};
  EXPECT_EQ(backgroundPixelToMm(b, 0, 0), (std::array<double, 2>{-5.0, 12.0}));
  const auto p = backgroundPixelToMm(b, 100, 40);  // 100 columns right, 40 rows down
  EXPECT_NEAR(p[0], 15.0, 1e-12);
  EXPECT_NEAR(p[1], 0.0, 1e-12);
  // Written relative to the file, read back absolute, equal.
  const fs::path dir = fs::temp_directory_path() / "needlelab_bg_test";
  fs::create_directories(dir / "images");
  Phantom ph = loadPhantom(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  b.file = (dir / "images" / "slice.png").string();
  ph.background = b;
  savePhantom(ph, dir / "plan.json");
  std::ifstream in(dir / "plan.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"file\": \"images/slice.png\""), std::string::npos);
  EXPECT_EQ(loadPhantom(dir / "plan.json"), ph);
  // Bad fields are refused by name.
  auto refuse = [&](const std::string& background, const std::string& field) {
    nlohmann::json doc = nlohmann::json::parse(text);
    doc["background"] = nlohmann::json::parse(background);
    try {
      (void)parsePhantom(doc.dump(), "bad.json");
      ADD_FAILURE() << background;
    } catch (const PhantomError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refuse(R"({"file": "a.png", "pixel_spacing_mm": [0, 0.1]})", "background.pixel_spacing_mm[0]");
  refuse(R"({"file": "a.png", "opacity": 1.5})", "background.opacity");
  refuse(R"({"file": ""})", "background.file");
  refuse(R"({"file": "a.png", "origin_mm": [1]})", "background.origin_mm");
  fs::remove_all(dir);
}

// ---- Real clinical images: compression, colour, frames, ultrasound calibration ----

/// DCMTK's encoders, registered once: the tests write the compressed files they read.
void registerEncoders() {
  static std::once_flag once;
  std::call_once(once, [] {
    DJEncoderRegistration::registerCodecs();
    DJLSEncoderRegistration::registerCodecs();
    DcmRLEEncoderRegistration::registerCodecs();
  });
}

/// A 16-bit MONOCHROME2 8 × 6 slice with a ramp and a bright spot, uncompressed.
DcmFileFormat monochromeRamp() {
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.20", "MONOCHROME2", 6, 8, 16, 12, 0);
  std::vector<Uint16> px(48);
  for (int k = 0; k < 48; ++k) px[k] = static_cast<Uint16>(40 * k + (k == 19 ? 2000 : 0));
  ds->putAndInsertUint16Array(DCM_PixelData, px.data(), 48);
  return ff;
}

TEST(DicomSlice, LosslessJpegJpegLsAndRleDecodeToTheUncompressedPixels) {
  registerEncoders();
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_codecs";
  fs::create_directories(dir);
  DcmFileFormat plain = monochromeRamp();
  ASSERT_TRUE(plain.saveFile((dir / "plain.dcm").c_str(), EXS_LittleEndianExplicit).good());
  const DicomSlice reference = loadDicomSlice(dir / "plain.dcm");
  for (const E_TransferSyntax xfer : {EXS_JPEGProcess14SV1, EXS_JPEGLSLossless, EXS_RLELossless}) {
    DcmFileFormat ff = monochromeRamp();
    const DcmRepresentationParameter* params = nullptr;
    DJ_RPLossless lossless;
    if (xfer == EXS_JPEGProcess14SV1) params = &lossless;
    ASSERT_TRUE(ff.getDataset()->chooseRepresentation(xfer, params).good()) << DcmXfer(xfer).getXferName();
    ASSERT_TRUE(ff.getDataset()->canWriteXfer(xfer)) << DcmXfer(xfer).getXferName();
    const fs::path f = dir / (std::string("x") + std::to_string(static_cast<int>(xfer)) + ".dcm");
    ASSERT_TRUE(ff.saveFile(f.c_str(), xfer).good()) << DcmXfer(xfer).getXferName();
    const DicomSlice s = loadDicomSlice(f);
    EXPECT_EQ(s.transfer_syntax, DcmXfer(xfer).getXferName());
    EXPECT_EQ(s.gray, reference.gray) << DcmXfer(xfer).getXferName();
    EXPECT_EQ(s.window_center, reference.window_center);
  }
  fs::remove_all(dir);
}

/// An 8-bit colour 4 × 2 slice of `photometric` with three samples a pixel.
fs::path writeColour(const fs::path& file, const char* photometric, Uint16 planar, const std::vector<Uint8>& px) {
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.21", photometric, 2, 4, 8, 8, 0);
  ds->putAndInsertUint16(DCM_SamplesPerPixel, 3);
  ds->putAndInsertUint16(DCM_PlanarConfiguration, planar);
  ds->putAndInsertUint8Array(DCM_PixelData, px.data(), px.size());
  EXPECT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  return file;
}

TEST(DicomSlice, RgbAndYbrImagesAreReadAsTheirLuminance) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_dicom_colour";
  fs::create_directories(dir);
  // Pure red, green, blue, white, black, grey 100, (200, 50, 10), (10, 200, 250).
  const std::vector<std::array<int, 3>> rgb = {{255, 0, 0},   {0, 255, 0},     {0, 0, 255},  {255, 255, 255},
                                               {0, 0, 0},     {100, 100, 100}, {200, 50, 10}, {10, 200, 250}};
  std::vector<Uint8> interleaved, planar(24);
  std::vector<std::uint8_t> luma;
  for (std::size_t k = 0; k < rgb.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      interleaved.push_back(static_cast<Uint8>(rgb[k][c]));
      planar[c * 8 + k] = static_cast<Uint8>(rgb[k][c]);
    }
    // Rec. 601 luma: the grey a colour image is shown in, over the full 0–255 range.
    luma.push_back(static_cast<std::uint8_t>(std::lround(0.299 * rgb[k][0] + 0.587 * rgb[k][1] + 0.114 * rgb[k][2])));
  }
  const DicomSlice a = loadDicomSlice(writeColour(dir / "rgb.dcm", "RGB", 0, interleaved));
  EXPECT_EQ(a.gray, luma);
  EXPECT_EQ(a.photometric, "RGB");
  EXPECT_EQ(loadDicomSlice(writeColour(dir / "rgb_planar.dcm", "RGB", 1, planar)).gray, luma);
  // YBR_FULL: the first sample is the luminance, whatever Cb and Cr are.
  std::vector<Uint8> ybr;
  for (std::uint8_t y : luma) ybr.insert(ybr.end(), {y, 17, 240});
  EXPECT_EQ(loadDicomSlice(writeColour(dir / "ybr.dcm", "YBR_FULL", 0, ybr)).gray, luma);
  // YBR_FULL_422: Y1 Y2 Cb Cr for each pair of pixels.
  std::vector<Uint8> ybr422;
  for (std::size_t k = 0; k < luma.size(); k += 2) ybr422.insert(ybr422.end(), {luma[k], luma[k + 1], 90, 160});
  {
    DcmFileFormat ff;
    DcmDataset* ds = ff.getDataset();
    putHeader(ds, "1.2.826.0.1.3680043.2.1143.22", "YBR_FULL_422", 2, 4, 8, 8, 0);
    ds->putAndInsertUint16(DCM_SamplesPerPixel, 3);
    ds->putAndInsertUint16(DCM_PlanarConfiguration, 0);
    ds->putAndInsertUint8Array(DCM_PixelData, ybr422.data(), ybr422.size());
    ASSERT_TRUE(ff.saveFile((dir / "ybr422.dcm").c_str(), EXS_LittleEndianExplicit).good());
  }
  EXPECT_EQ(loadDicomSlice(dir / "ybr422.dcm").gray, luma);
  // A palette image is refused by its photometric interpretation.
  {
    DcmFileFormat ff;
    putHeader(ff.getDataset(), "1.2.826.0.1.3680043.2.1143.23", "PALETTE COLOR", 2, 4, 8, 8, 0);
    ff.getDataset()->putAndInsertUint8Array(DCM_PixelData, interleaved.data(), 8);
    ASSERT_TRUE(ff.saveFile((dir / "palette.dcm").c_str(), EXS_LittleEndianExplicit).good());
  }
  try {
    (void)loadDicomSlice(dir / "palette.dcm");
    ADD_FAILURE() << "a palette image was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("'PALETTE COLOR'"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(DicomSlice, AJpegCompressedUltrasoundFrameIsDecodedNearItsPixels) {
  registerEncoders();
  // A YBR_FULL_422 baseline JPEG as ultrasound systems export: an RGB 16 × 16 gradient
  // compressed lossily; the decoder turns it back into RGB and the luminance stays close.
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_jpeg_baseline.dcm";
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.24", "RGB", 16, 16, 8, 8, 0);
  ds->putAndInsertUint16(DCM_SamplesPerPixel, 3);
  ds->putAndInsertUint16(DCM_PlanarConfiguration, 0);
  std::vector<Uint8> px;
  std::vector<double> luma;
  for (int r = 0; r < 16; ++r) {
    for (int c = 0; c < 16; ++c) {
      const int red = 8 * c + 60, green = 6 * r + 40, blue = 120;
      px.insert(px.end(), {static_cast<Uint8>(red), static_cast<Uint8>(green), static_cast<Uint8>(blue)});
      luma.push_back(0.299 * red + 0.587 * green + 0.114 * blue);
    }
  }
  ds->putAndInsertUint8Array(DCM_PixelData, px.data(), px.size());
  ASSERT_TRUE(ds->chooseRepresentation(EXS_JPEGProcess1, nullptr).good());
  ASSERT_TRUE(ds->canWriteXfer(EXS_JPEGProcess1));
  ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_JPEGProcess1).good());
  const DicomSlice s = loadDicomSlice(file);
  ASSERT_EQ(s.gray.size(), luma.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < luma.size(); ++k) worst = std::max(worst, std::fabs(s.gray[k] - luma[k]));
  EXPECT_LT(worst, 12.0) << "a smooth gradient at the default quality";
  EXPECT_GT(worst, 0.0) << "lossy: the file was really compressed";
  fs::remove(file);
}

TEST(DicomSlice, ATransferSyntaxNoCodecDecodesIsRefusedByName) {
  // JPEG 2000 pixel data (Debian's DCMTK has no codec for it): a well-formed encapsulated
  // element with one fragment.
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_j2k.dcm";
  {
    DcmFileFormat ff;
    DcmDataset* ds = ff.getDataset();
    putHeader(ds, "1.2.826.0.1.3680043.2.1143.25", "MONOCHROME2", 4, 4, 8, 8, 0);
    auto* pixels = new DcmPixelData(DCM_PixelData);
    auto* sequence = new DcmPixelSequence(DCM_PixelSequenceTag);
    sequence->insert(new DcmPixelItem(DCM_PixelItemTag));  // the empty offset table
    auto* fragment = new DcmPixelItem(DCM_PixelItemTag);
    const Uint8 codestream[8] = {0xFF, 0x4F, 0xFF, 0x51, 0, 0, 0, 0};
    fragment->putUint8Array(codestream, 8);
    sequence->insert(fragment);
    pixels->putOriginalRepresentation(EXS_JPEG2000LosslessOnly, nullptr, sequence);
    ds->insert(pixels, true);
    ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_JPEG2000LosslessOnly).good());
  }
  try {
    (void)loadDicomSlice(file);
    ADD_FAILURE() << "JPEG 2000 pixel data were read";
  } catch (const ImageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("JPEG 2000"), std::string::npos) << what;
    EXPECT_NE(what.find(UID_JPEG2000LosslessOnlyTransferSyntax), std::string::npos) << what;
  }
  fs::remove(file);
}

TEST(DicomSlice, AMultiFrameFileOpensAtTheChosenFrameAndRefusesOneItHasNot) {
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_frames.dcm";
  DcmFileFormat ff;
  DcmDataset* ds = ff.getDataset();
  putHeader(ds, "1.2.826.0.1.3680043.2.1143.26", "MONOCHROME2", 1, 2, 8, 8, 0);
  ds->putAndInsertString(DCM_NumberOfFrames, "3");
  ds->putAndInsertString(DCM_WindowCenter, "128");  // the identity window of 8 bits
  ds->putAndInsertString(DCM_WindowWidth, "256");
  const Uint8 px[6] = {0, 10, 100, 110, 200, 210};  // frame k: 100 k, 100 k + 10
  ds->putAndInsertUint8Array(DCM_PixelData, px, 6);
  ASSERT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
  for (int k = 0; k < 3; ++k) {
    const DicomSlice s = loadDicomSlice(file, k);
    EXPECT_EQ(s.frames, 3);
    EXPECT_EQ(s.frame, k);
    EXPECT_EQ(s.gray, (std::vector<std::uint8_t>{px[2 * k], px[2 * k + 1]})) << "frame " << k;
  }
  EXPECT_EQ(loadDicomSlice(file).gray, loadDicomSlice(file, 0).gray);  // the first by default
  try {
    (void)loadDicomSlice(file, 3);
    ADD_FAILURE() << "frame 3 of 3 was read";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3 asked for, but the file has 3 frames"), std::string::npos)
        << e.what();
  }
  fs::remove(file);
}

TEST(DicomSlice, AnUltrasoundRegionsCalibrationGivesTheSpacingWhenNoPixelSpacingIs) {
  const fs::path file = fs::temp_directory_path() / "needlelab_dicom_us.dcm";
  auto write = [&](Uint16 unit, bool pixel_spacing) {
    DcmFileFormat ff;
    DcmDataset* ds = ff.getDataset();
    putHeader(ds, "1.2.826.0.1.3680043.2.1143.27", "MONOCHROME2", 2, 2, 8, 8, 0);
    if (pixel_spacing) ds->putAndInsertString(DCM_PixelSpacing, "0.3\\0.4");
    // A first region in seconds (a Doppler strip: no length), then the B-mode region in cm.
    for (const auto& [units, dx, dy] : {std::tuple<Uint16, double, double>{4, 0.01, 0.02},
                                        std::tuple<Uint16, double, double>{unit, 0.021, -0.017}}) {
      DcmItem* region = nullptr;
      EXPECT_TRUE(ds->findOrCreateSequenceItem(DCM_SequenceOfUltrasoundRegions, region, -2).good());
      region->putAndInsertUint16(DCM_PhysicalUnitsXDirection, units);
      region->putAndInsertUint16(DCM_PhysicalUnitsYDirection, units);
      region->putAndInsertFloat64(DCM_PhysicalDeltaX, dx);
      region->putAndInsertFloat64(DCM_PhysicalDeltaY, dy);
    }
    const Uint8 px[4] = {0, 1, 2, 3};
    ds->putAndInsertUint8Array(DCM_PixelData, px, 4);
    EXPECT_TRUE(ff.saveFile(file.c_str(), EXS_LittleEndianExplicit).good());
    return loadDicomSlice(file);
  };
  const DicomSlice us = write(3, false);
  ASSERT_TRUE(us.has_spacing);
  EXPECT_EQ(us.spacing_source, "SequenceOfUltrasoundRegions");
  EXPECT_DOUBLE_EQ(us.spacing_mm[0], 0.21);  // 0.021 cm a pixel
  EXPECT_DOUBLE_EQ(us.spacing_mm[1], 0.17);  // its size: rows may count upwards
  EXPECT_FALSE(write(4, false).has_spacing) << "regions in seconds give no length";
  const DicomSlice both = write(3, true);
  EXPECT_EQ(both.spacing_source, "PixelSpacing");
  EXPECT_DOUBLE_EQ(both.spacing_mm[0], 0.4);
  fs::remove(file);
}

TEST(BackgroundImage, TheFrameOfAMultiFrameImageRoundTripsAndABadOneIsRefusedByName) {
  const fs::path dir = fs::temp_directory_path() / "needlelab_background_frame";
  fs::create_directories(dir);
  std::ifstream in(NEEDLELAB_PHANTOM_DIR "/prostate.json");
  nlohmann::json doc = nlohmann::json::parse(in);
  doc["background"] = {{"file", "cine.dcm"}, {"frame", 7}};
  const fs::path f = dir / "p.json";
  std::ofstream(f) << doc.dump();
  const Phantom p = loadPhantom(f.string());
  ASSERT_TRUE(p.background);
  EXPECT_EQ(p.background->frame, 7);
  savePhantom(p, (dir / "q.json").string());
  EXPECT_EQ(loadPhantom((dir / "q.json").string()).background->frame, 7);
  // Frame 0 is not written: files without a frame stay as they were.
  Phantom first = p;
  first.background->frame = 0;
  savePhantom(first, (dir / "r.json").string());
  std::ifstream r(dir / "r.json");
  EXPECT_FALSE(nlohmann::json::parse(r)["background"].contains("frame"));
  for (const nlohmann::json& bad : {nlohmann::json(-1), nlohmann::json(1.5), nlohmann::json("2")}) {
    doc["background"]["frame"] = bad;
    std::ofstream(f, std::ios::trunc) << doc.dump();
    try {
      (void)loadPhantom(f.string());
      ADD_FAILURE() << "frame " << bad.dump() << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("background.frame"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace needlelab
