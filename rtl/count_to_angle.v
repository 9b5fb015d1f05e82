// count_to_angle: encoder count to a 32-bit turn fraction by a constant multiply and shift.
//
// Function
//   theta = ((count * M + 2^(SH-1)) >> SH) mod 2^32, for count in 0 .. CPR-1, with
//   SH = CW + 1 and M = round(2^(32+SH) / CPR) (round half up), both derived from CPR.
//   theta approximates the exact angle t = count * 2^32 / CPR (2^32 = one turn).
//
// Error bound: |theta - t| < 3/4 LSB for every count in 0 .. CPR-1 (so within 1 LSB).
//   Write M = 2^(32+SH) / CPR + e with |e| <= 1/2. Then
//     count * M / 2^SH = t + count * e / 2^SH, and |count * e / 2^SH| <= (CPR-1) / 2^(SH+1).
//   CW = clog2(CPR) gives 2^CW >= CPR, so 2^(SH+1) = 2^(CW+2) >= 4 CPR and that term is
//   below 1/4. Adding 2^(SH-1) before the shift rounds to nearest: one more error of at most
//   1/2. Hence |theta - t| < 1/2 + 1/4 = 3/4.
//   Since t <= 2^32 - 2^32/CPR and 2^32/CPR >= 2 for CPR <= 2^31, theta < 2^32: the truncation
//   to 32 bits never wraps. The model (nsfpga.model.angle) checks the bound exhaustively.
//   M lies in [2^33, 2^34) (because 2^(CW-1) < CPR <= 2^CW), so it is a 34-bit constant; it
//   is computed below with (34 + SH)-bit localparams (no 32-bit intermediate anywhere).
//
// Pipeline: 2 stages, full throughput (one count per clock).
//   stage 1 registers the product count * M, stage 2 adds 2^(SH-1), shifts and registers theta.
//   A count accepted at rising edge t is on m_axis_angle (m_axis_tvalid high) from edge t + 1
//   and can be taken at edge t + 2 at the earliest: latency 2 clocks.
//   Backpressure: a stage advances when it is empty or the stage after it advances, so
//   s_axis_tready = !v1 || !v2 || m_axis_tready (combinational from m_axis_tready);
//   m_axis_tvalid never depends on m_axis_tready; data is held while valid && !ready.
//
// Parameters
//   CPR  counts per revolution (2 .. 2^31 - 1)
//   CW   count width, clog2(CPR)
//   TW   width of the tuser side band, passed through unchanged
//
// Ports
//   clk, rst                 clock, synchronous active-high reset (clears the valids)
//   s_axis_tvalid/tready     input stream handshake
//   s_axis_count[CW-1:0]     encoder count, u(CW), 0 .. CPR-1
//   s_axis_tuser[TW-1:0]     side band travelling with the count
//   m_axis_tvalid/tready     output stream handshake
//   m_axis_angle[31:0]       theta, u32 turn fraction
//   m_axis_tuser[TW-1:0]     the side band of that count
`default_nettype none

module count_to_angle #(
    parameter CPR = 460800,
    parameter CW  = $clog2(CPR),
    parameter TW  = 1
) (
    input  wire          clk,
    input  wire          rst,
    input  wire          s_axis_tvalid,
    output wire          s_axis_tready,
    input  wire [CW-1:0] s_axis_count,
    input  wire [TW-1:0] s_axis_tuser,
    output wire          m_axis_tvalid,
    input  wire          m_axis_tready,
    output wire [31:0]   m_axis_angle,
    output wire [TW-1:0] m_axis_tuser
);

    localparam integer SH = CW + 1;
    localparam integer MW = 34;
    localparam integer NW = MW + SH;
    localparam integer PW = CW + MW;

    localparam [NW-1:0] ONE   = {{(NW-1){1'b0}}, 1'b1};
    localparam [NW-1:0] NUM   = ONE << (33 + SH);
    localparam integer  CPR_I = CPR;
    localparam [NW-1:0] CPR_W = {{(NW-32){1'b0}}, CPR_I};
    localparam [NW-1:0] M2    = NUM / CPR_W;
    localparam [NW-1:0] M_W   = (M2 + ONE) >> 1;
    localparam [MW-1:0] M     = M_W[MW-1:0];

    localparam [PW-1:0] HALF = {{(PW-1){1'b0}}, 1'b1} << (SH - 1);

    reg          v1;
    reg [PW-1:0] prod;
    reg [TW-1:0] user1;
    reg          v2;
    reg [31:0]   angle;
    reg [TW-1:0] user2;

    wire adv2 = !v2 || m_axis_tready;
    wire adv1 = !v1 || adv2;

    wire [PW-1:0] count_w  = {{MW{1'b0}}, s_axis_count};
    wire [PW-1:0] m_w      = {{CW{1'b0}}, M};
    wire [PW-1:0] rounded  = prod + HALF;
    wire [31:0]   theta    = rounded[SH+31:SH];
    // The fraction bits dropped by the rounding shift, and bit 32 (always 0, see header).
    wire          unused_rounded = &{1'b0, rounded[SH-1:0], rounded[PW-1]};

    assign s_axis_tready = adv1;
    assign m_axis_tvalid = v2;
    assign m_axis_angle  = angle;
    assign m_axis_tuser  = user2;

    always @(posedge clk) begin
        if (rst) begin
            v1 <= 1'b0;
            v2 <= 1'b0;
        end else begin
            if (adv1) v1 <= s_axis_tvalid;
            if (adv2) v2 <= v1;
        end
    end

    always @(posedge clk) begin
        if (adv1 && s_axis_tvalid) begin
            prod  <= count_w * m_w;
            user1 <= s_axis_tuser;
        end
        if (adv2 && v1) begin
            angle <= theta;
            user2 <= user1;
        end
    end

endmodule

`default_nettype wire
