// seek_accumulator: Fourier sums of one seek with a single time-multiplexed CORDIC, and the
// on-chip heading by vectoring those sums.
//
// Function
//   Per record (theta = s_axis_angle, S = s_axis_sum): the CORDIC rotates (S << G, 0) by theta,
//   then X += x_out, Y += y_out, n += 1. So X ~ K 2^G sum S cos theta, Y ~ K 2^G sum S sin theta.
//   finish: once no rotation is in flight, the same CORDIC vectors (X, Y):
//     heading   = atan2(Y, X), u32 turn fraction in [0, 2^32)
//     magnitude = K |(X, Y)| ~ K^2 2^G |sum S e^(j theta)|
//   For gyro samples y = R + A cos(theta - psi) the heading is psi, the angle where the gyro
//   output peaks. K = prod sqrt(1 + 2^-2i) ~ 1.6468 (see cordic.v), not compensated.
//   Only CWID = XW + 2 bits are built, once: the rotation of S << G in the wide core is bit
//   identical to a rotation in a narrower core (floor shifts do not depend on the width).
//   nsfpga.model.accumulator.accumulate computes the same numbers bit for bit.
//
// Protocol
//   clear  (pulse) zeroes X, Y, n, heading_valid, overflow and cancels a pending finish. An
//          operation still in flight in the CORDIC is discarded when it completes. A record
//          accepted at the same edge as clear belongs to the new seek. clear wins over finish.
//   finish (pulse) clears heading_valid, waits until the rotation in flight (if any) is
//          accumulated, then vectors (X, Y); heading_valid (a level) rises with the result.
//          s_axis_tready is low from the edge after finish until the vectoring is done.
//          Records arriving after that are accumulated on top (clear starts a new seek).
//   Capacity: at most 2^PW records. A record arriving when n = 2^PW is taken and dropped,
//          and sets overflow (sticky until clear or rst).
//   busy   high while a rotation or a vectoring is in flight or a finish is pending.
//
// Timing
//   A record accepted at edge E0 enters the CORDIC at E0; X, Y, n are updated at edge
//   E0 + ITER + 2 and s_axis_tready is high again the clock after: one record per
//   ITER + 3 clocks (33 for ITER = 30). After finish is sampled with nothing in flight,
//   heading, magnitude and heading_valid are registered ITER + 3 edges later.
//
// Number formats (docs/fixed-point.md)
//   S          s(SW) window sum
//   S << G     s(SW + G), sign-extended to the CORDIC width s(CWID)
//   X, Y       s(XW), XW = SW + G + 2 + PW: |x_out| <= K 2^(SW-1+G) (+ a few LSB) < 2^(SW+G),
//              so 2^PW of them stay below 2^(XW-2) in magnitude
//   heading    u32 turn fraction
//   magnitude  u(CWID); |(X, Y)| < sqrt(2) 2^(XW-1) fits the CORDIC's W-2 = XW bit input rule
//
// Parameters
//   SW    window sum width          G     guard bits (S is shifted left by G)
//   PW    log2 of the record capacity ITER  CORDIC micro-rotations
//   XW    accumulator width, SW + G + 2 + PW (leave at the default)
//   CWID  CORDIC width, XW + 2 (leave at the default)
//
// Ports
//   clk, rst                 clock, synchronous active-high reset (same state as clear)
//   clear, finish            pulses, see Protocol
//   s_axis_tvalid/tready     record handshake
//   s_axis_angle[31:0]       theta, u32 turn fraction
//   s_axis_sum[SW-1:0]       S, signed window sum
//   acc_x, acc_y[XW-1:0]     X, Y (signed)
//   acc_n[PW:0]              records accumulated (0 .. 2^PW)
//   heading[31:0]            atan2(Y, X), valid while heading_valid
//   magnitude[CWID-1:0]      K |(X, Y)|, valid while heading_valid
//   heading_valid            level: set when the vectoring finished, cleared by clear/finish
//   busy                     see Protocol
//   overflow                 a record was dropped because n was 2^PW
`default_nettype none

module seek_accumulator #(
    parameter SW   = 44,
    parameter G    = 16,
    parameter PW   = 12,
    parameter ITER = 30,
    parameter XW   = SW + G + 2 + PW,
    parameter CWID = XW + 2
) (
    input  wire                   clk,
    input  wire                   rst,
    input  wire                   clear,
    input  wire                   finish,
    input  wire                   s_axis_tvalid,
    output wire                   s_axis_tready,
    input  wire        [31:0]     s_axis_angle,
    input  wire signed [SW-1:0]   s_axis_sum,
    output wire signed [XW-1:0]   acc_x,
    output wire signed [XW-1:0]   acc_y,
    output wire        [PW:0]     acc_n,
    output wire        [31:0]     heading,
    output wire        [CWID-1:0] magnitude,
    output wire                   heading_valid,
    output wire                   busy,
    output wire                   overflow
);

    localparam [1:0] S_IDLE = 2'd0;
    localparam [1:0] S_ROT  = 2'd1;
    localparam [1:0] S_VEC  = 2'd2;

    reg        [1:0]      state;
    reg                   fin_pend;
    reg                   discard;
    reg signed [XW-1:0]   x_acc;
    reg signed [XW-1:0]   y_acc;
    reg        [PW:0]     n_acc;
    reg        [31:0]     head_r;
    reg        [CWID-1:0] mag_r;
    reg                   hv_r;
    reg                   ovf_r;

    wire                   c_s_tready;
    wire                   c_m_tvalid;
    wire signed [CWID-1:0] c_m_x;
    wire signed [CWID-1:0] c_m_y;
    wire        [31:0]     c_m_z;

    wire idle = (state == S_IDLE);
    wire full = n_acc[PW];

    wire signed [CWID-1:0] rot_x = {{(CWID - SW - G){s_axis_sum[SW-1]}}, s_axis_sum, {G{1'b0}}};
    wire signed [CWID-1:0] vec_x = {{(CWID - XW){x_acc[XW-1]}}, x_acc};
    wire signed [CWID-1:0] vec_y = {{(CWID - XW){y_acc[XW-1]}}, y_acc};

    wire rec_take  = idle && !fin_pend && c_s_tready && s_axis_tvalid;
    wire c_s_valid = idle && c_s_tready && (fin_pend || (s_axis_tvalid && !full));

    // Rotation outputs fit in XW bits (header); the vectoring leaves y ~ 0 unused.
    wire unused_cordic = &{1'b0, c_m_x[CWID-1:XW], c_m_y[CWID-1:XW], 1'b0};

    cordic #(
        .W    (CWID),
        .ITER (ITER)
    ) u_cordic (
        .clk           (clk),
        .rst           (rst),
        .s_axis_tvalid (c_s_valid),
        .s_axis_tready (c_s_tready),
        .s_axis_mode   (fin_pend),
        .s_axis_x      (fin_pend ? vec_x : rot_x),
        .s_axis_y      (fin_pend ? vec_y : {CWID{1'b0}}),
        .s_axis_z      (s_axis_angle),
        .m_axis_tvalid (c_m_tvalid),
        .m_axis_tready (1'b1),
        .m_axis_x      (c_m_x),
        .m_axis_y      (c_m_y),
        .m_axis_z      (c_m_z)
    );

    assign s_axis_tready = idle && !fin_pend && c_s_tready;
    assign acc_x         = x_acc;
    assign acc_y         = y_acc;
    assign acc_n         = n_acc;
    assign heading       = head_r;
    assign magnitude     = mag_r;
    assign heading_valid = hv_r;
    assign busy          = !idle || fin_pend;
    assign overflow      = ovf_r;

    always @(posedge clk) begin
        if (rst) begin
            state    <= S_IDLE;
            fin_pend <= 1'b0;
            discard  <= 1'b0;
            x_acc    <= {XW{1'b0}};
            y_acc    <= {XW{1'b0}};
            n_acc    <= {(PW + 1){1'b0}};
            head_r   <= 32'd0;
            mag_r    <= {CWID{1'b0}};
            hv_r     <= 1'b0;
            ovf_r    <= 1'b0;
        end else begin
            case (state)
                S_IDLE: begin
                    if (c_s_valid && c_s_tready) begin
                        state    <= fin_pend ? S_VEC : S_ROT;
                        fin_pend <= 1'b0;
                    end
                    if (rec_take && full) ovf_r <= 1'b1;
                end
                S_ROT: begin
                    if (c_m_tvalid) begin
                        state <= S_IDLE;
                        if (!discard) begin
                            x_acc <= x_acc + c_m_x[XW-1:0];
                            y_acc <= y_acc + c_m_y[XW-1:0];
                            n_acc <= n_acc + 1'b1;
                        end
                    end
                end
                S_VEC: begin
                    if (c_m_tvalid) begin
                        state <= S_IDLE;
                        if (!discard) begin
                            head_r <= c_m_z;
                            mag_r  <= c_m_x;
                            hv_r   <= 1'b1;
                        end
                    end
                end
                default: state <= S_IDLE;
            endcase

            if (c_m_tvalid) discard <= 1'b0;

            if (clear) begin
                x_acc    <= {XW{1'b0}};
                y_acc    <= {XW{1'b0}};
                n_acc    <= {(PW + 1){1'b0}};
                hv_r     <= 1'b0;
                ovf_r    <= 1'b0;
                fin_pend <= 1'b0;
                if ((!idle && !c_m_tvalid) || (idle && fin_pend)) discard <= 1'b1;
            end else if (finish) begin
                fin_pend <= 1'b1;
                hv_r     <= 1'b0;
            end
        end
    end

endmodule

`default_nettype wire
